#pragma once
// One error format for every file steercal reads (vehicle, maneuver, coefficient, sweep
// sidecar, pipeline state). Each problem is one line,
//   FILE:LINE:COL: FIELD: got VALUE; expected RULE
// and an unknown key's rule ends with "did you mean KEY?" when a known key is close. A
// reader collects every problem of a file, then throws one InputFileError listing them
// all in file order, headed "KIND file FILE: N problem(s):".

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace steercal {

/// A place in a file, 1-based; line 0 means the file as a whole (shown as 1:1).
struct InputPosition {
  int line = 0;
  int column = 0;
};

class InputFileError : public std::runtime_error {
 public:
  /// `kind` names the sort of file: "vehicle", "maneuver", "coefficient", ...
  InputFileError(std::string_view kind, std::string file, std::vector<std::string> problems);
  /// One problem that belongs to no single place (a set of files that do not match).
  explicit InputFileError(const std::string& message);

  const std::string& file() const { return file_; }
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::string file_;
  std::vector<std::string> problems_;
};

/// Every problem found in one file, before the reader throws them at once.
class InputProblems {
 public:
  explicit InputProblems(std::string source) : source_(std::move(source)) {}

  void add(InputPosition at, std::string_view field, std::string_view got, std::string_view rule);
  bool empty() const { return problems_.empty(); }
  const std::string& source() const { return source_; }

  /// The problem lines, in file order.
  std::vector<std::string> lines() const;

  /// Throws Error(source, lines()) if there is any problem; Error is the reader's subclass
  /// of InputFileError.
  template <typename Error>
  void throwIfAny() const {
    if (!empty()) throw Error(source_, lines());
  }

 private:
  struct Problem {
    InputPosition at;
    std::string text;
  };
  std::string source_;
  std::vector<Problem> problems_;
};

/// The known key a mistyped one most likely meant: a small edit distance (case-insensitive),
/// or the key with its unit suffix forgotten (`toe` for `toe_deg`).
std::optional<std::string> closestKey(std::string_view typed,
                                      const std::vector<std::string>& known);

/// The rule an unknown key breaks, in `where` ("the top level", "steering", ...): the near
/// key ("did you mean stiffness?") or else the list of keys.
std::string unknownKeyRule(std::string_view typed, const std::vector<std::string>& known,
                           std::string_view where);

/// `s` in ASCII lower case (keys and special values compare case-insensitively).
std::string lowercase(std::string_view s);

/// A value as an error message shows it: cut to kMaxShownValue characters, with "..."
/// when cut.
inline constexpr std::size_t kMaxShownValue = 60;
std::string shownValue(std::string text);

/// The rule for a key given twice.
inline constexpr std::string_view kDuplicateKeyRule = "each key once";

}  // namespace steercal

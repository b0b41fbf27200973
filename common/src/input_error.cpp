#include "steercal/common/input_error.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <utility>

#include "steercal/common/enum_names.hpp"

namespace steercal {
namespace {

std::string joinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += "\n" + line;
  return out;
}

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

std::string positionText(const std::string& source, InputPosition at) {
  if (at.line <= 0) return source + ":1:1";
  return source + ":" + std::to_string(at.line) + ":" + std::to_string(std::max(at.column, 1));
}

}  // namespace

std::string lowercase(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string shownValue(std::string text) {
  if (text.size() > kMaxShownValue) text = text.substr(0, kMaxShownValue) + "...";
  return text;
}

InputFileError::InputFileError(std::string_view kind, std::string file,
                               std::vector<std::string> problems)
    : std::runtime_error(std::string(kind) + " file " + file + ": " +
                         std::to_string(problems.size()) + " problem(s):" + joinLines(problems)),
      file_(std::move(file)),
      problems_(std::move(problems)) {}

InputFileError::InputFileError(const std::string& message)
    : std::runtime_error(message), problems_{message} {}

void InputProblems::add(InputPosition at, std::string_view field, std::string_view got,
                        std::string_view rule) {
  problems_.push_back({at, positionText(source_, at) + ": " + std::string(field) + ": got " +
                               std::string(got) + "; expected " + std::string(rule)});
}

std::vector<std::string> InputProblems::lines() const {
  auto sorted = problems_;
  std::stable_sort(sorted.begin(), sorted.end(), [](const Problem& a, const Problem& b) {
    return std::pair(a.at.line, a.at.column) < std::pair(b.at.line, b.at.column);
  });
  std::vector<std::string> lines;
  for (const auto& p : sorted) lines.push_back(p.text);
  return lines;
}

std::optional<std::string> closestKey(std::string_view typed,
                                      const std::vector<std::string>& known) {
  const std::string t = lowercase(typed);
  std::optional<std::string> best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& candidate : known) {
    const std::string c = lowercase(candidate);
    const std::size_t allowed = std::max<std::size_t>(1, std::min<std::size_t>(3, c.size() / 3));
    std::size_t d = editDistance(t, c);
    if (c.starts_with(t + "_")) d = std::min(d, allowed);
    if (d <= allowed && d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  return best;
}

std::string unknownKeyRule(std::string_view typed, const std::vector<std::string>& known,
                           std::string_view where) {
  if (const auto near = closestKey(typed, known))
    return "a key of " + std::string(where) + "; did you mean " + *near + "?";
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  return "one of the keys of " + std::string(where) + ": " + list;
}

std::string orList(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

}  // namespace steercal

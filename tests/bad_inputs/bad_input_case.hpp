#pragma once
// One case of the bad-input suite, as the manifests in tests/bad_inputs/cases/*.yaml write it
// (docs/reliability.md, "The bad-input suite"): a steercal command line that must fail with
// a given exit code and message, the inputs to derive before it runs, and nothing left in
// its output directory.

#include <filesystem>
#include <string>
#include <vector>

namespace steercal::bad_inputs {

struct Replacement {
  std::string old_text, new_text;  // old_text must occur exactly once
};

// A JSON edit: the value at a JSON pointer replaced by raw text, which need not be JSON
// (1e400, a quoted number, a generated nesting), or the key removed.
struct JsonEdit {
  std::string pointer, raw;
  bool remove = false;
};

// A file made in the case's scratch directories before the command runs. Its content comes
// from exactly one of `from` (a file, then edited by `replace` and `json`), `text`,
// `generate` (a generator keyword with its size) or `make` (a socket).
struct Derivation {
  std::string to;
  std::string from;
  bool set = false;  // from and to are coefficient-set prefixes: copy the four files
  std::string text;
  bool has_text = false;
  std::string generate;
  long long size = 0;
  std::string make;
  std::vector<Replacement> replace;
  std::vector<JsonEdit> json;
  std::vector<int> delete_lines;  // 1-based, after the edits: a row missing from a table
  long long drop_tail = 0;        // bytes cut from the end, last: a file truncated mid-row
  bool unchanged = false;         // an existing output the failed command must leave as it was
};

struct BadInputCase {
  std::string name;
  std::string kind;   // the manifest's file name without .yaml: vehicle, maneuver, ...
  std::string where;  // manifest file:line, for failure messages
  std::vector<std::string> args;
  std::vector<Derivation> derive;
  int exit_code = 1;
  std::vector<std::string> stderr_has;
  int timeout_s = 60;
  // A defect the case shows today, reported to be fixed: while it fails, the case is
  // skipped with its failures shown; once it passes, it fails until this is removed.
  std::string defect;
  std::string problem;  // non-empty: the manifest entry itself is wrong
};

// Every case of every manifest in `directory`, sorted by manifest then file order. A
// manifest that cannot be read gives one case whose `problem` says why, so it fails loudly
// rather than silently running fewer cases.
std::vector<BadInputCase> loadCases(const std::filesystem::path& directory);

}  // namespace steercal::bad_inputs

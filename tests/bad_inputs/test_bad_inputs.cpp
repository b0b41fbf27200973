// The data-driven bad-input suite (docs/reliability.md, "The bad-input suite"): every case of
// tests/bad_inputs/cases/*.yaml runs the real steercal binary on a bad input and checks its
// exit code, that its message names the problem, that the message is clean
// (message_rules.hpp), and that nothing was left in its output directory.

#include <gtest/gtest.h>

#include <fstream>
#include <map>

#include "bad_input_case.hpp"
#include "child_process.hpp"
#include "derive.hpp"
#include "fixture.hpp"
#include "message_rules.hpp"

namespace steercal::bad_inputs {

// gtest names a failing parameter by this rather than by its bytes.
void PrintTo(const BadInputCase& c, std::ostream* os) {
  *os << c.name;
}

namespace {

const std::filesystem::path kSource = STEERCAL_SOURCE_DIR;
const std::filesystem::path kSteercal = STEERCAL_EXECUTABLE;
const std::filesystem::path kScratch = STEERCAL_BINARY_DIR "/tests/bad_inputs";

bool mentions(const BadInputCase& c, const std::string& placeholder) {
  std::string all;
  for (const std::string& a : c.args) all += a;
  for (const Derivation& d : c.derive) {
    all += d.from + d.text + d.to;
    for (const Replacement& r : d.replace) all += r.new_text;
  }
  return all.find(placeholder) != std::string::npos;
}

std::string shown(const std::vector<std::string>& args) {
  std::string line = "steercal";
  for (std::size_t k = 1; k < args.size(); ++k) line += " " + args[k];
  return line;
}

std::string clipped(const std::string& text) {
  return text.size() <= 6000 ? text : text.substr(0, 6000) + "\n[... clipped]";
}

class BadInput : public ::testing::TestWithParam<BadInputCase> {};

TEST_P(BadInput, IsRefusedCleanly) {
  const BadInputCase& c = GetParam();
  ASSERT_TRUE(c.problem.empty()) << "manifest: " << c.problem;

  const std::filesystem::path root = kScratch / "cases" / c.name;
  const std::filesystem::path work = root / "work";
  const std::filesystem::path out = root / "out";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(work);
  std::filesystem::create_directories(out);
  Placeholders placeholders{{"@DATA@", (kSource / "data").string()},
                            {"@FILES@", (kSource / "tests/bad_inputs/files").string()},
                            {"@WORK@", work.string()},
                            {"@OUT@", out.string()}};
  if (mentions(c, "@FIXTURE@")) {
    std::filesystem::path fixture;
    ASSERT_NO_THROW(fixture = fixtureDirectory(kSteercal, kSource / "data", kScratch)) << c.where;
    placeholders["@FIXTURE@"] = fixture.string();
  }

  // The inputs, and the existing files the failed command must leave as they were.
  std::map<std::filesystem::path, std::string> unchanged;
  for (const Derivation& d : c.derive) {
    try {
      derive(d, placeholders, kSource);
    } catch (const std::exception& e) {
      FAIL() << c.where << ": " << e.what();
    }
    const std::filesystem::path to = expand(d.to, placeholders);
    if (d.unchanged) {
      unchanged[to] = readText(to);
    } else {
      ASSERT_NE(to.parent_path(), out)
          << c.where << ": only an unchanged file may be made in @OUT@";
    }
  }

  std::vector<std::string> args{kSteercal.string()};
  for (const std::string& a : c.args) args.push_back(expand(a, placeholders));
  const ChildResult r = runChild(args, out, std::chrono::seconds(c.timeout_s));
  const std::string report = c.where + "\n$ " + shown(args) + "\nexit " +
                             std::to_string(r.exit_code) + ", " + std::to_string(r.seconds) +
                             " s\nstderr:\n" + clipped(r.err) + "\nstdout:\n" + clipped(r.out);

  std::vector<std::string> failures;
  if (r.timed_out) failures.push_back("still running after " + std::to_string(c.timeout_s) + " s");
  if (!r.timed_out && !r.exited) failures.push_back("killed by signal " + std::to_string(r.signal));
  if (r.exited && r.exit_code != c.exit_code)
    failures.push_back("exit code " + std::to_string(r.exit_code) + ", expected " +
                       std::to_string(c.exit_code));
  for (const std::string& s : c.stderr_has)
    if (r.err.find(expand(s, placeholders)) == std::string::npos)
      failures.push_back("stderr lacks '" + s + "'");
  for (const std::string& fault : messageFaults(r.err)) failures.push_back("stderr has " + fault);

  // Nothing left behind: @OUT@ holds only the unchanged files, and no temporary anywhere.
  // A pipeline's lock file stays by design (docs/reliability.md, "Concurrent runs").
  for (const auto& [path, text] : unchanged)
    if (!std::filesystem::is_regular_file(path) || readText(path) != text)
      failures.push_back(path.string() + " was changed");
  for (const std::filesystem::path& dir : {out, work}) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
      const std::string name = entry.path().filename().string();
      if (name.find(".tmp.") != std::string::npos)
        failures.push_back("a temporary was left: " + entry.path().string());
      else if (dir == out && !unchanged.count(entry.path()) && name != ".steercal.lock")
        failures.push_back("a file was left in @OUT@: " + entry.path().string());
    }
  }

  std::string listed;
  for (const std::string& f : failures) listed += "- " + f + "\n";
  if (c.defect.empty()) {
    EXPECT_TRUE(failures.empty()) << listed << report;
  } else if (failures.empty()) {
    ADD_FAILURE() << "the defect is fixed; remove its 'defect:' line\n"
                  << c.defect << "\n"
                  << report;
  } else {
    std::filesystem::remove_all(root);
    GTEST_SKIP() << "known defect: " << c.defect << "\n" << listed << report;
  }
  if (!HasFailure()) std::filesystem::remove_all(root);  // the generated files are large
}

INSTANTIATE_TEST_SUITE_P(Manifest, BadInput,
                         ::testing::ValuesIn(loadCases(kSource / "tests/bad_inputs/cases")),
                         [](const ::testing::TestParamInfo<BadInputCase>& param) {
                           return param.param.name;
                         });

}  // namespace
}  // namespace steercal::bad_inputs

#include "steercal/commands.hpp"

#include <cmath>
#include <iostream>

#include "steercal/common/output_cleanup.hpp"
#include "steercal/common/version.hpp"

namespace steercal::cli {

namespace {

/// A validator of a number against `accepts`, whose failure names the value and `rule`.
CLI::Validator numberCheck(bool (*accepts)(double), const std::string& rule) {
  return CLI::Validator(
      [accepts, rule](std::string& text) -> std::string {
        double value = 0.0;
        if (!CLI::detail::lexical_cast(text, value) || !accepts(value))
          return "got " + text + "; expected " + rule;
        return {};
      },
      "NUMBER");
}

}  // namespace

const CLI::Validator kPositiveNumber =
    numberCheck([](double x) { return std::isfinite(x) && x > 0.0; }, "a finite number above 0");
const CLI::Validator kNonNegativeNumber =
    numberCheck([](double x) { return std::isfinite(x) && x >= 0.0; }, "a finite number >= 0");
const CLI::Validator kFiniteNumber =
    numberCheck([](double x) { return std::isfinite(x); }, "a finite number");

namespace {

void addCommands(CLI::App& app) {
  app.set_version_flag("--version", std::string("steercal ") + kToolVersion);
  app.require_subcommand(1);
  addCheckCommand(app);
  addCornerCommand(app);
  addSweepCommand(app);
  addFitCommand(app);
  addSimulateCommand(app);
  addCompareCommand(app);
  addCrvCommand(app);
  addTuneCommand(app);
  addBenchCommand(app);
  addDriveCommand(app);
  addPipelineCommand(app);
}

/// Prints the error and returns its exit code. CLI11 reports a first word that names no
/// command only as "A subcommand is required"; that error names the word and the commands.
int exitOnParseError(const CLI::App& app, const CLI::ParseError& error) {
  const std::vector<std::string> words = app.remaining();
  if (!app.get_subcommands().empty() || words.empty() || words.front().rfind('-', 0) == 0)
    return app.exit(error);
  std::string names;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; }))
    names += (names.empty() ? "" : ", ") + command->get_name();
  return app.exit(CLI::ExtrasError(
      "'" + words.front() + "' is not a steercal command; expected one of " + names,
      CLI::ExitCodes::ExtrasError));
}

}  // namespace

std::string runSubcommand(const std::vector<std::string>& args) {
  CLI::App app{"steercal"};
  addCommands(app);
  std::vector<const char*> argv{"steercal"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    return std::string("bad arguments: ") + e.what();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

int runCommandLine(int argc, const char* const* argv) {
  CLI::App app{
      "steercal: front-suspension kinematics, steering functions and vehicle models "
      "for driving simulators. Values are SI unless they carry a unit (mm, deg)."};
  addCommands(app);
  removeTemporariesOnSignals();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return exitOnParseError(app, e);
  } catch (const std::exception& e) {
    const std::string name = app.get_subcommands().empty()
                                 ? "steercal"
                                 : "steercal " + app.get_subcommands().front()->get_name();
    std::cerr << name << ": error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

}  // namespace steercal::cli

#pragma once
// The `steercal` subcommands. Each registers itself on the top-level CLI11 app; its
// callback throws CommandError (or a library error) on failure, which main() reports with a
// non-zero exit code.

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace steercal::cli {

class CommandError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Option checks for numbers that say the rule in words ("a number above 0"): CLI11's own
/// PositiveNumber and NonNegativeNumber print the range's upper end, DBL_MAX, in 309 digits.
extern const CLI::Validator kPositiveNumber;
extern const CLI::Validator kNonNegativeNumber;
extern const CLI::Validator kFiniteNumber;

void addCheckCommand(CLI::App& app);
void addCornerCommand(CLI::App& app);
void addSweepCommand(CLI::App& app);
void addFitCommand(CLI::App& app);
void addSimulateCommand(CLI::App& app);
void addBenchCommand(CLI::App& app);
void addCompareCommand(CLI::App& app);
void addCrvCommand(CLI::App& app);
void addTuneCommand(CLI::App& app);
void addPipelineCommand(CLI::App& app);
void addDriveCommand(CLI::App& app);

/// Parses and runs; returns the process exit code. Errors go to stderr.
int runCommandLine(int argc, const char* const* argv);

/// Runs one subcommand in this process (args without the program name); returns the error
/// message, empty on success. The pipeline's stages run this way.
std::string runSubcommand(const std::vector<std::string>& args);

}  // namespace steercal::cli

#pragma once
// Rendering figures with gnuplot (Debian gnuplot-nox): the caller writes the data and the
// script; this runs it and reports failure with gnuplot's own messages.

#include <filesystem>
#include <fstream>
#include <string>

namespace steercal::report {

/// Runs `gnuplot SCRIPT` in the script's directory. Throws std::runtime_error when gnuplot
/// is missing or fails, quoting its error output.
void runGnuplot(const std::filesystem::path& script);

/// Gnuplot's literal for a number; non-finite values become the missing-data marker "?".
std::string gnuplotNumber(double value);

}  // namespace steercal::report

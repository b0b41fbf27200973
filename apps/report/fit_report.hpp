#pragma once
// The report of one fit: statistics, coefficients, fitted against exact curves and the
// residual map, as Markdown with gnuplot figures.

#include <filesystem>

#include "steercal/fit/coefficient_file.hpp"
#include "steercal/kinematics/sweep.hpp"

namespace steercal::report {

/// Writes DIRECTORY/STEM.md with STEM_curves.png and STEM_residual.png beside it; returns
/// the page's path. `sweep` is the table the function was fitted to.
std::filesystem::path writeFitReport(const fit::CoefficientFile& file, const SweepResult& sweep,
                                     const std::filesystem::path& coefficient_path,
                                     const std::filesystem::path& directory);

}  // namespace steercal::report

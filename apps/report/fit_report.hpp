#pragma once
// The report of one fit: statistics, coefficients, fitted against exact curves and the
// residual map, as Markdown with gnuplot figures.

#include <filesystem>

#include "report/report_files.hpp"
#include "steercal/fit/coefficient_file.hpp"
#include "steercal/kinematics/sweep.hpp"

namespace steercal::report {

/// DIRECTORY/STEM.md with STEM_curves.png and STEM_residual.png (and their data and script)
/// beside it, rendered but not yet written. `sweep` is the table the function was fitted to.
ReportFiles fitReport(const fit::CoefficientFile& file, const SweepResult& sweep,
                      const std::filesystem::path& coefficient_path,
                      const std::filesystem::path& directory);

}  // namespace steercal::report

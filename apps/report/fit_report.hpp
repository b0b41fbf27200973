#pragma once
// The report of one fit: statistics, coefficients, fitted against exact curves and the
// residual map, as Markdown with gnuplot figures.

#include <filesystem>
#include <string>

#include "report/report_files.hpp"
#include "steercal/fit/coefficient_file.hpp"
#include "steercal/kinematics/sweep.hpp"

namespace steercal::report {

/// How reports and messages show a target's values: degrees for the angles, mm for the
/// wheel centre.
struct DisplayUnit {
  std::string quantity;  // "steer angle delta", "wheel centre y", ...
  const char* unit;      // "deg" or "mm"
  const char* si_unit;   // "rad" or "m"
  double per_si;         // shown value per SI value
};
DisplayUnit displayUnit(fit::Target target);

/// DIRECTORY/STEM.md with STEM_curves.png and STEM_residual.png (and their data and script)
/// beside it, rendered but not yet written. `sweep` is the table the function was fitted to.
ReportFiles fitReport(const fit::CoefficientFile& file, const SweepResult& sweep,
                      const std::filesystem::path& coefficient_path,
                      const std::filesystem::path& directory);

}  // namespace steercal::report

#pragma once
// The kinematic characteristics report of a sweep: a Markdown page with the design-position
// table, steering, bump-steer, camber and roll figures, and gnuplot plots beside it.

#include <filesystem>
#include <string>

#include "report/report_files.hpp"
#include "steercal/kinematics/sweep.hpp"
#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::report {

struct SweepProvenance {
  std::string vehicle_file;
  std::string vehicle_sha256;
  std::string sweep_csv;
};

/// DIRECTORY/characteristics.md and its PNG figures (gnuplot's), rendered but not yet
/// written.
ReportFiles sweepReport(const VehicleSpec& spec, const SweepResult& sweep,
                        const SweepProvenance& provenance, const std::filesystem::path& directory);

}  // namespace steercal::report

#pragma once
// The kinematic characteristics report of a sweep: a Markdown page with the design-position
// table, steering, bump-steer, camber and roll figures, and gnuplot plots beside it.

#include <filesystem>
#include <string>

#include "steercal/kinematics/sweep.hpp"
#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::report {

struct SweepProvenance {
  std::string vehicle_file;
  std::string vehicle_sha256;
  std::string sweep_csv;
};

/// Writes DIRECTORY/characteristics.md and its PNG figures. The figures need gnuplot;
/// the Markdown page is written atomically. Returns the path of the page.
std::filesystem::path writeSweepReport(const VehicleSpec& spec, const SweepResult& sweep,
                                       const SweepProvenance& provenance,
                                       const std::filesystem::path& directory);

}  // namespace steercal::report

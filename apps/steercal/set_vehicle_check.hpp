#pragma once
// A coefficient set describes one car's kinematics: each file records the SHA-256 of the
// vehicle file it was fitted to. Run on another car, the set steers that car's wheels as the
// first car's would; steercal says so, and refuses under --strict.

#include <CLI/CLI.hpp>
#include <string>

#include "steercal/kinematics/vehicle_file.hpp"

namespace steercal::cli {

/// Adds --strict to `command`: a set fitted to another car is an error, not a warning.
void addStrictOption(CLI::App& command, bool& strict);

/// Compares the set at `prefix` with `vehicle` (read from `vehicle_path`): a warning on
/// stderr after `command`'s name, or, when `strict`, a CommandError. Returns whether they
/// match.
bool checkSetIsForVehicle(const std::string& command, const std::string& prefix,
                          const std::string& vehicle_path, const LoadedVehicle& vehicle,
                          bool strict);

}  // namespace steercal::cli

#include "steercal/set_vehicle_check.hpp"

#include <fmt/format.h>

#include <iostream>

#include "steercal/commands.hpp"
#include "steercal/dynamics/vehicle/steering_files.hpp"
#include "steercal/fit/coefficient_file.hpp"

namespace steercal::cli {

void addStrictOption(CLI::App& command, bool& strict) {
  command.add_flag("--strict", strict,
                   "Refuse a coefficient set fitted to another vehicle file (by its SHA-256) "
                   "rather than warn");
}

bool checkSetIsForVehicle(const std::string& command, const std::string& prefix,
                          const std::string& vehicle_path, const LoadedVehicle& vehicle,
                          bool strict) {
  // The set's four files share one car (dynamics::loadSteeringFiles checks it).
  const fit::CoefficientFile first =
      fit::readCoefficientFile(dynamics::steeringFileNames(prefix)[0]);
  const fit::CoefficientProvenance& fitted = first.provenance;
  if (fitted.vehicle_sha256 == vehicle.sha256) return true;
  const std::string message = fmt::format(
      "coefficient set {} was fitted to the vehicle file {} (SHA-256 {}), but --vehicle {} has "
      "SHA-256 {}: its functions describe the first car's kinematics, not this one's",
      prefix, fitted.vehicle_file, fitted.vehicle_sha256, vehicle_path, vehicle.sha256);
  if (strict) throw CommandError(message + " (refused under --strict)");
  std::cerr << "steercal " << command << ": warning: " << message << " (--strict refuses this)\n";
  return false;
}

}  // namespace steercal::cli

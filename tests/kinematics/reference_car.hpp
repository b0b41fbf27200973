#pragma once
// The bundled reference car, loaded once per test program.

#include <string>

#include "steercal/kinematics/vehicle_file.hpp"

namespace steercal::testing {

inline std::string referenceVehiclePath() {
  return STEERCAL_SOURCE_DIR "/data/vehicles/reference.yaml";
}

inline const VehicleSpec& referenceCar() {
  static const VehicleSpec spec = loadVehicleFile(referenceVehiclePath());
  return spec;
}

}  // namespace steercal::testing

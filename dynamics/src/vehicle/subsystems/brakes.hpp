#pragma once
#include "steercal/dynamics/vehicle/vehicle_forces.hpp"

namespace steercal::dynamics {

/// The friction brakes, where the vehicle file has them: one element on the four spins,
/// scaled by the brake input u[kBrakeInput].
void addBrakes(const VehicleSpec& spec, const VehicleModel& vehicle,
               ForceElements<double>& elements);

}  // namespace steercal::dynamics

#pragma once
#include "steercal/dynamics/vehicle/vehicle_forces.hpp"

namespace steercal::dynamics {

/// The springs, dampers, bump stops and anti-roll bar: front coil-overs (chassis to LCA),
/// rear springs and dampers (chassis to axle), bump stops where the vehicle file has them,
/// and the front bar on the two LCA angles.
void addSuspensionForces(const VehicleSpec& spec, const VehicleModel& vehicle,
                         const SpringPreloads& preloads, ForceElements<double>& elements);

}  // namespace steercal::dynamics

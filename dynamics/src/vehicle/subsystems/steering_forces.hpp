#pragma once
#include "steercal/dynamics/vehicle/vehicle_forces.hpp"

namespace steercal::dynamics {

/// Torque mode's steering column (docs/forces.md): the driver's torque on the steering
/// wheel, the torsion bar and assist down to the pinion, the rack's friction and its end
/// stops. Nothing in angle mode, where the rack is driven.
void addSteeringForces(const VehicleSpec& spec, const VehicleModel& vehicle,
                       ForceElements<double>& elements);

}  // namespace steercal::dynamics

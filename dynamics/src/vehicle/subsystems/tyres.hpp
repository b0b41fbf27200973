#pragma once
#include "steercal/dynamics/vehicle/vehicle_forces.hpp"

namespace steercal::dynamics {

/// The four tyres, one per wheel, each with the law of its axle's tyre section.
void addTyres(const VehicleSpec& spec, const VehicleModel& vehicle, LongitudinalMode mode,
              VehicleForces& forces);

}  // namespace steercal::dynamics

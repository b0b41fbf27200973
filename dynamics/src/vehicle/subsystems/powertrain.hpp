#pragma once
#include "steercal/dynamics/vehicle/vehicle_forces.hpp"

namespace steercal::dynamics {

/// The powertrain (docs/forces.md): the engine, whose speed is the first-order state
/// kEngineSpeedState, the launch clutch, gearbox and open differential, driving the driven
/// axle's wheels against the chassis, from the throttle and gear inputs.
void addPowertrain(const VehicleSpec& spec, const VehicleModel& vehicle,
                   ForceElements<double>& elements);

}  // namespace steercal::dynamics

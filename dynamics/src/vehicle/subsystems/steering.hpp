#pragma once
#include "vehicle_build.hpp"

namespace steercal::dynamics {

/// The pinion and column (when the recipe has them, and always in torque mode, with the
/// steering wheel above the torsion bar) and the rack, on the chassis.
void addSteering(VehicleBuild& build);
/// The rack–pinion gear r = c·θ_pinion, when the model has a pinion.
void addRackPinionGear(VehicleBuild& build);
/// The rack's driving constraint r = r(t), the model's last constraint.
void addRackDriver(VehicleBuild& build, RackMotion rack);

}  // namespace steercal::dynamics

#pragma once
#include "vehicle_build.hpp"

namespace steercal::dynamics {

/// The rear axle on a free joint to the chassis (names its six coordinates) with its two
/// wheels, and the springs' and dampers' attachments.
void addRearAxle(VehicleBuild& build);
/// The four links locating the axle: lower and upper on each side, distance constraints.
void addRearLinks(VehicleBuild& build);

}  // namespace steercal::dynamics

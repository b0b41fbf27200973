#pragma once
#include "front_corner.hpp"
#include "vehicle_build.hpp"

namespace steercal::dynamics {

/// The chassis on its free joint to the ground, with the mass the front-corner variant
/// moves onto it; names x, y, z, roll, pitch, yaw.
void addChassis(VehicleBuild& build, const FrontCornerVariant& front);

}  // namespace steercal::dynamics

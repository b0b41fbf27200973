#pragma once
// A front-corner variant: how one front corner (LCA, upper arm, knuckle, wheel, tie rod) is
// represented. The registry's recipe names one per model; the builder calls it for the
// mass it moves onto the chassis, its bodies, and its loop closures, each side in turn.

#include <vector>

#include "vehicle_build.hpp"

namespace steercal::dynamics {

struct FrontCornerVariant {
  const char* name;
  /// Appends the mass this variant moves onto the chassis for one side.
  void (*chassis_parts)(const VehicleSpec& spec, Side side, std::vector<RigidBodySpec>& parts);
  /// Adds one side's bodies; registers the LCA angle and the wheel.
  void (*bodies)(VehicleBuild& build, Side side);
  /// Adds one side's loop-closure constraints.
  void (*loop_closures)(VehicleBuild& build, Side side);
};

/// Model 1: the UCA a body on its revolute, a ball joint to the knuckle
/// (front_double_wishbone.cpp).
extern const FrontCornerVariant kDoubleWishbone;
/// Models 2 and 3: the UCA as a revolute–spherical composite (front_rs_composite.cpp).
extern const FrontCornerVariant kRevoluteSphericalComposite;
/// Model 4: the wheel swings with the LCA and steers by fitted functions (front_swing_arm.cpp).
extern const FrontCornerVariant kSwingArm;
/// Model 4k: the same swing arm, whose wheel also moves along the fitted wheel-centre path
/// (front_swing_arm.cpp).
extern const FrontCornerVariant kKinematicSwingArm;

/// The wheel position of one side's front wheel.
constexpr WheelPosition frontWheel(Side side) {
  return side == Side::Left ? WheelPosition::FrontLeft : WheelPosition::FrontRight;
}

/// The LCA from its parts on its revolute to the chassis (LCA_B → LCA_F): names its angle,
/// records z(θ) and the front spring's attachments. Returns the body.
int addLca(VehicleBuild& build, Side side, const std::vector<RigidBodySpec>& parts);
/// Models 1–3: the knuckle from its parts (and, with decoupled spins, the wheel's share) on
/// a ball joint at LCA_U, and the wheel on the spindle about the design spin axis.
void addKnuckleAndWheel(VehicleBuild& build, Side side, std::vector<RigidBodySpec> knuckle_parts);
/// The tie rod from the rack (TIEROD_C) to the knuckle (TIEROD_U), a distance constraint.
void addTieRod(VehicleBuild& build, Side side);
/// No mass moved onto the chassis.
void noChassisParts(const VehicleSpec& spec, Side side, std::vector<RigidBodySpec>& parts);

}  // namespace steercal::dynamics

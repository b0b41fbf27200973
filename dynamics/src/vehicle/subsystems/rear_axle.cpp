#include "rear_axle.hpp"

#include <cmath>

namespace steercal::dynamics {
namespace {

/// Spin axis from design toe and camber (docs/conventions.md), pointing left on both sides.
Vec3 spinAxis(const Alignment& alignment, Side side) {
  const double steer = -sideSign(side) * alignment.toe, camber = alignment.camber;
  return {-std::sin(steer) * std::cos(camber), std::cos(steer) * std::cos(camber),
          -sideSign(side) * std::sin(camber)};
}

constexpr WheelPosition rearWheel(Side side) {
  return side == Side::Left ? WheelPosition::RearLeft : WheelPosition::RearRight;
}

}  // namespace

void addRearAxle(VehicleBuild& build) {
  const VehicleSpec& spec = build.spec;
  const WheelInertiaSpec& wheel = spec.masses.rear_wheel;
  const bool decoupled = build.recipe.decoupled_spins;
  VehicleModel& v = build.vehicle;
  const Vec3 axle_centre = 0.5 * (spec.rear.corner(Side::Left)[RearPoint::SPINDLE] +
                                  spec.rear.corner(Side::Right)[RearPoint::SPINDLE]);
  build.axle_centre = axle_centre;
  std::vector<RigidBodySpec> parts{spec.masses.rear_axle};
  if (decoupled)
    for (Side side : kBothSides)
      parts.push_back(wheelCarrierShare(wheel, spec.rear.corner(side)[RearPoint::SPINDLE],
                                        spinAxis(spec.rear.corner(side).alignment, side)));
  v.rear_axle = build.addBody(makeBody("rear_axle", combineBodies(parts), axle_centre,
                                       JointType::Free, v.chassis, axle_centre));
  using C = VehicleCoordinate;
  build.name(v.rear_axle, std::array{C::RearAxleX, C::RearAxleY, C::RearAxleZ, C::RearAxleRoll,
                                     C::RearAxlePitch, C::RearAxleYaw});
  for (Side side : kBothSides) {
    const std::size_t s = sideIndex(side);
    const RearCornerSpec& c = spec.rear.corner(side);
    const Vec3 centre = c[RearPoint::SPINDLE];
    addWheel(build, rearWheel(side), wheelOwnInertia(wheel, decoupled), centre, v.rear_axle,
             centre - axle_centre, spinAxis(c.alignment, side));
    v.attachments.rear_spring_top[s] = {v.chassis, c[RearPoint::SPRING_C]};
    v.attachments.rear_spring_bottom[s] = {v.rear_axle, c[RearPoint::SPRING_A] - axle_centre};
    v.attachments.rear_damper_top[s] = {v.chassis, c[RearPoint::SHOCK_C]};
    v.attachments.rear_damper_bottom[s] = {v.rear_axle, c[RearPoint::SHOCK_A] - axle_centre};
    v.attachments.travel_point[static_cast<std::size_t>(rearWheel(side))] = {v.rear_axle,
                                                                             centre - axle_centre};
  }
}

void addRearLinks(VehicleBuild& build) {
  for (Side side : kBothSides) {
    const RearCornerSpec& c = build.spec.rear.corner(side);
    for (auto [chassis_end, axle_end] :
         {std::pair{RearPoint::LOWER_LINK_C, RearPoint::LOWER_LINK_A},
          std::pair{RearPoint::UPPER_LINK_C, RearPoint::UPPER_LINK_A}}) {
      Constraint link;
      link.type = ConstraintType::Distance;
      link.a = {build.vehicle.rear_axle, c[axle_end] - build.axle_centre};
      link.b = {build.vehicle.chassis, c[chassis_end]};
      link.length = (c[axle_end] - c[chassis_end]).norm();
      build.vehicle.model.addConstraint(link);
    }
  }
}

}  // namespace steercal::dynamics

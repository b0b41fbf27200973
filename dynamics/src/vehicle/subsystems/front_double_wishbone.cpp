// Model 1's front corner: LCA and UCA on revolutes to the chassis, the knuckle on a ball
// joint at LCA_U, closed by the UCA's ball joint and the tie rod.

#include "front_corner.hpp"

namespace steercal::dynamics {
namespace {

void doubleWishboneBodies(VehicleBuild& build, Side side) {
  const std::size_t s = sideIndex(side);
  const FrontCornerSpec& c = build.spec.front.corner(side);
  const MassSpec& masses = build.spec.masses;
  addLca(build, side, {masses.lca[s]});
  build.uca[s] =
      build.addBody(makeBody("uca_" + std::string(sideName(side)), masses.uca[s],
                             c[FrontPoint::UCA_B], JointType::Revolute, build.vehicle.chassis,
                             c[FrontPoint::UCA_B], c[FrontPoint::UCA_F] - c[FrontPoint::UCA_B]));
  build.name(build.uca[s], std::array{side == Side::Left ? VehicleCoordinate::UcaLeft
                                                         : VehicleCoordinate::UcaRight});
  addKnuckleAndWheel(build, side, {masses.knuckle[s]});
}

void doubleWishboneLoopClosures(VehicleBuild& build, Side side) {
  const std::size_t s = sideIndex(side);
  const FrontCornerSpec& c = build.spec.front.corner(side);
  Constraint ball_joint;
  ball_joint.type = ConstraintType::Spherical;
  ball_joint.a = {build.knuckle[s], c[FrontPoint::UCA_U] - c[FrontPoint::LCA_U]};
  ball_joint.b = {build.uca[s], c[FrontPoint::UCA_U] - c[FrontPoint::UCA_B]};
  build.vehicle.model.addConstraint(ball_joint);
  addTieRod(build, side);
}

}  // namespace

extern const FrontCornerVariant kDoubleWishbone{"double wishbone", noChassisParts,
                                                doubleWishboneBodies, doubleWishboneLoopClosures};

}  // namespace steercal::dynamics

// Models 2 and 3's front corner: the UCA as a revolute–spherical composite, UCA_U held on
// its circle about the UCA axis; its mass split between the knuckle and the chassis.

#include "front_corner.hpp"
#include "uca_split.hpp"

namespace steercal::dynamics {
namespace {

void compositeChassisParts(const VehicleSpec& spec, Side side, std::vector<RigidBodySpec>& parts) {
  parts.push_back(splitUca(spec, side).chassis_part);
}

void compositeBodies(VehicleBuild& build, Side side) {
  const std::size_t s = sideIndex(side);
  const MassSpec& masses = build.spec.masses;
  addLca(build, side, {masses.lca[s]});
  addKnuckleAndWheel(build, side, {masses.knuckle[s], splitUca(build.spec, side).knuckle_part});
}

void compositeLoopClosures(VehicleBuild& build, Side side) {
  const FrontCornerSpec& c = build.spec.front.corner(side);
  const Vec3 pivot = c[FrontPoint::UCA_B], axis = (c[FrontPoint::UCA_F] - pivot).normalized();
  const Vec3 arm = c[FrontPoint::UCA_U] - pivot;
  Constraint upper;
  upper.type = ConstraintType::RevoluteSpherical;
  upper.a = {build.vehicle.chassis, pivot};
  upper.axis = axis;
  upper.offset = axis.dot(arm);
  upper.length = (arm - upper.offset * axis).norm();
  upper.b = {build.knuckle[sideIndex(side)], c[FrontPoint::UCA_U] - c[FrontPoint::LCA_U]};
  build.vehicle.model.addConstraint(upper);
  addTieRod(build, side);
}

}  // namespace

extern const FrontCornerVariant kRevoluteSphericalComposite{
    "revolute-spherical composite", compositeChassisParts, compositeBodies, compositeLoopClosures};

}  // namespace steercal::dynamics

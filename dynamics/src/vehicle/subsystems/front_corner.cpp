#include "front_corner.hpp"

#include "steercal/kinematics/corner_geometry.hpp"

namespace steercal::dynamics {

int addLca(VehicleBuild& build, Side side, const std::vector<RigidBodySpec>& parts) {
  const std::size_t s = sideIndex(side);
  const FrontCornerSpec& c = build.spec.front.corner(side);
  const CornerGeometry g = makeCornerGeometry(build.spec, side);
  VehicleModel& v = build.vehicle;
  v.lca_height_amplitude[s] = g.lca_height_amplitude;
  v.lca_height_phase[s] = g.lca_height_phase;
  v.lca_height_offset[s] = g.lca_height_offset;
  const Vec3 lca_b = c[FrontPoint::LCA_B];
  v.lca[s] =
      build.addBody(makeBody("lca_" + std::string(sideName(side)), combineBodies(parts), lca_b,
                             JointType::Revolute, v.chassis, lca_b, c[FrontPoint::LCA_F] - lca_b));
  build.name(v.lca[s], std::array{lcaAngle(side)});
  v.attachments.front_spring_top[s] = {v.chassis, c[FrontPoint::SPRING_C]};
  v.attachments.front_spring_bottom[s] = {v.lca[s], c[FrontPoint::SPRING_A] - lca_b};
  v.attachments.travel_point[static_cast<std::size_t>(frontWheel(side))] = {
      v.lca[s], c[FrontPoint::LCA_U] - lca_b};
  return v.lca[s];
}

void addKnuckleAndWheel(VehicleBuild& build, Side side, std::vector<RigidBodySpec> knuckle_parts) {
  const std::size_t s = sideIndex(side);
  const FrontCornerSpec& c = build.spec.front.corner(side);
  const Vec3 wheel_axis = makeCornerGeometry(build.spec, side).design_spin_axis;
  const Vec3 lca_b = c[FrontPoint::LCA_B], lca_u = c[FrontPoint::LCA_U],
             spindle = c[FrontPoint::SPINDLE];
  const WheelInertiaSpec& wheel = build.spec.masses.front_wheel;
  const bool decoupled = build.recipe.decoupled_spins;
  if (decoupled) knuckle_parts.push_back(wheelCarrierShare(wheel, spindle, wheel_axis));
  build.knuckle[s] =
      build.addBody(makeBody("knuckle_" + std::string(sideName(side)), combineBodies(knuckle_parts),
                             lca_u, JointType::Spherical, build.vehicle.lca[s], lca_u - lca_b));
  addWheel(build, frontWheel(side), wheelOwnInertia(wheel, decoupled), spindle, build.knuckle[s],
           spindle - lca_u, wheel_axis);
}

void addTieRod(VehicleBuild& build, Side side) {
  const FrontCornerSpec& c = build.spec.front.corner(side);
  Constraint tie_rod;
  tie_rod.type = ConstraintType::Distance;
  tie_rod.a = {build.knuckle[sideIndex(side)], c[FrontPoint::TIEROD_U] - c[FrontPoint::LCA_U]};
  tie_rod.b = {build.vehicle.rack, c[FrontPoint::TIEROD_C]};
  tie_rod.length = (c[FrontPoint::TIEROD_U] - c[FrontPoint::TIEROD_C]).norm();
  build.vehicle.model.addConstraint(tie_rod);
}

void noChassisParts(const VehicleSpec&, Side, std::vector<RigidBodySpec>&) {}

}  // namespace steercal::dynamics

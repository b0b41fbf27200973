#include "steercal/kinematics/corner_geometry.hpp"

#include <cmath>

#include "steercal/kinematics/corner_kinematics.hpp"

namespace steercal {

CornerGeometry makeCornerGeometry(const VehicleSpec& spec, Side side) {
  const FrontCornerSpec& corner = spec.front.corner(side);
  CornerGeometry g;
  g.side = side;
  g.side_sign = sideSign(side);
  g.lca_pivot = corner[FrontPoint::LCA_B];
  g.lca_axis = (corner[FrontPoint::LCA_F] - corner[FrontPoint::LCA_B]).normalized();
  g.uca_pivot = corner[FrontPoint::UCA_B];
  g.uca_axis = (corner[FrontPoint::UCA_F] - corner[FrontPoint::UCA_B]).normalized();
  g.lca_ball = corner[FrontPoint::LCA_U];
  g.uca_ball = corner[FrontPoint::UCA_U];
  g.tierod_inner = corner[FrontPoint::TIEROD_C];
  g.tierod_outer = corner[FrontPoint::TIEROD_U];
  g.wheel_centre = corner[FrontPoint::SPINDLE];
  g.spring_lower = corner[FrontPoint::SPRING_A];

  // Toe-in is positive on both sides while δ is positive to the left: δ0 = −side·toe.
  const double steer = -g.side_sign * corner.alignment.toe;
  const double camber = corner.alignment.camber;
  g.design_spin_axis = Vec3(-std::sin(steer) * std::cos(camber), std::cos(steer) * std::cos(camber),
                            -g.side_sign * std::sin(camber));

  // The tie rod's length is whatever the hardpoints say; the validator has checked any
  // explicitly given length against it.
  g.tie_rod_length = (g.tierod_outer - g.tierod_inner).norm();
  g.lca_rotation_range = spec.front.lca_rotation_range;
  g.rack_travel = spec.steering.rack_travel;
  g.tyre_radius = spec.tyres.front.unloaded_radius;

  // LCA_U = pivot + (v·e)e + cos θ·v⊥ + sin θ·(e × v⊥), so its height changes by
  // a(cos θ − 1) + b sin θ with a = v⊥_z, b = (e × v⊥)_z.
  const Vec3 v = g.lca_ball - g.lca_pivot;
  const Vec3 v_perp = v - v.dot(g.lca_axis) * g.lca_axis;
  const double a = v_perp.z();
  const double b = g.lca_axis.cross(v_perp).z();
  g.lca_height_amplitude = std::hypot(a, b);
  g.lca_height_phase = std::atan2(b, a);
  g.lca_height_offset = a;

  const BranchIndicators design = branchIndicators(g, 0.0, 0.0, Eigen::Vector4d::Zero());
  g.design_upper_branch = design.upper;
  g.design_tierod_branch = design.tierod;
  return g;
}

}  // namespace steercal

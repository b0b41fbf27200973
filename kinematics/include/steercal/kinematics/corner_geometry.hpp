#pragma once
// The constant model of one double-wishbone front corner (Model 1), built once from the
// vehicle spec. Everything here is in the chassis frame at design position (docs/conventions.md).
//
// Coordinates of the corner (the Model 1 tree, docs/vehicle-models.md):
//   lca_angle   θ_L  LCA revolute about LCA_B→LCA_F (right-hand rule), 0 at design;
//   uca_angle   θ_U  UCA revolute about UCA_B→UCA_F, 0 at design;
//   knuckle     (α, β, ψ)  spherical joint at LCA_U, relative to the LCA:
//               R_knuckle = R_LCA(θ_L) · Rz(ψ) · Ry(β) · Rx(α). The Cardan singularity is
//               at β = ±90°, far outside the working range; steering is mostly ψ.
// The knuckle frame coincides with the chassis frame at design.
// Inputs: rack r (TIEROD_C moves by (0, r, 0)) and wheel height z (vertical displacement of
// LCA_U from design, positive in bump), which fixes θ_L in closed form.

#include <Eigen/Core>

#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal {

struct CornerGeometry {
  Side side = Side::Left;
  double side_sign = 1.0;  // +1 left, −1 right

  // Revolute axes: a point on the axis and the unit direction back → front.
  Vec3 lca_pivot, lca_axis;
  Vec3 uca_pivot, uca_axis;

  // Design positions of the points that move.
  Vec3 lca_ball;      // LCA_U
  Vec3 uca_ball;      // UCA_U
  Vec3 tierod_inner;  // TIEROD_C with the rack centred
  Vec3 tierod_outer;  // TIEROD_U
  Vec3 wheel_centre;  // SPINDLE
  Vec3 spring_lower;  // SPRING_A, on the LCA

  /// Unit wheel spin axis at design, pointing left (+y) on both sides, from design toe and
  /// camber: s = (−sin δ0 cos γ0, cos δ0 cos γ0, −side·sin γ0), δ0 = −side·toe.
  Vec3 design_spin_axis;

  double tie_rod_length = 0.0;
  double lca_rotation_range = 0.0;  // rad each way
  double rack_travel = 0.0;         // m each way
  double tyre_radius = 0.0;         // unloaded, for contact point, scrub and trail

  // LCA_U's height change in closed form: z(θ_L) = ρ·cos(θ_L − θ0) − ρ·cos θ0.
  double lca_height_amplitude = 0.0;  // ρ, m
  double lca_height_phase = 0.0;      // θ0, rad
  double lca_height_offset = 0.0;     // ρ·cos θ0, m

  /// Signs of the two loops' assembly-branch indicators at design (see CornerSolver).
  double design_upper_branch = 0.0;
  double design_tierod_branch = 0.0;
};

/// Builds one side's corner from the spec. The branch indicators are evaluated at design.
CornerGeometry makeCornerGeometry(const VehicleSpec& spec, Side side);

}  // namespace steercal

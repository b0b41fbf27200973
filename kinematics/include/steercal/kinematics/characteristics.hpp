#pragma once
// Suspension characteristics of a solved corner pose (docs/conventions.md,
// docs/kinematics.md#sweeps).
//
//   δ = atan2(−s_x, s_y), γ = atan2(−side·s_z, √(s_x² + s_y²)) for the spin axis s (pointing
//   left on both sides); road-frame angles apply the same formulas to Rx(φ)·s.
//   toe      = −side·δ_chassis (toe-in positive on both sides).
//   caster   = atan2(−k_x, k_z), positive with the top of the kingpin axis k rearward.
//   KPI      = atan2(−side·k_y, k_z), positive with the top of k inboard.
//   The kingpin axis k runs from LCA_U to UCA_U.
//   Scrub radius and mechanical trail are measured in the ground plane through the contact
//   point (the lowest point of the unloaded wheel disc), normal to the chassis z axis:
//   scrub is positive when the contact point lies outboard of the kingpin axis' ground
//   intersection, trail is positive when that intersection lies ahead of the contact point.
//   Both are measured along the wheel's heading frame (x = s × n normalised, y = n × x).

#include <ceres/jet.h>

#include <cmath>

#include "steercal/common/rotation.hpp"
#include "steercal/kinematics/corner_geometry.hpp"
#include "steercal/kinematics/corner_solver.hpp"

namespace steercal {

template <typename T>
struct CornerCharacteristics {
  T delta_chassis{}, gamma_chassis{};
  T delta_road{}, gamma_road{};
  T toe{}, caster{}, kingpin_inclination{};
  T scrub_radius{}, trail{};
  Vector3<T> wheel_centre = Vector3<T>::Zero();
  T wheel_centre_travel{};  // vertical, chassis frame, from design; positive in bump
};

/// Steer angle δ and camber γ of a spin axis (docs/conventions.md).
template <typename T>
void steerAndCamber(const Vector3<T>& s, double side_sign, T& delta, T& gamma) {
  using std::atan2;
  using std::sqrt;
  delta = atan2(-s.x(), s.y());
  gamma = atan2(-side_sign * s.z(), sqrt(s.x() * s.x() + s.y() * s.y()));
}

template <typename T>
CornerCharacteristics<T> characteristics(const CornerGeometry& g, const CornerPose<T>& pose,
                                         double roll) {
  using std::atan2;
  CornerCharacteristics<T> c;
  steerAndCamber(pose.spin_axis, g.side_sign, c.delta_chassis, c.gamma_chassis);
  const Vector3<T> road_spin = rotationX(T(roll)) * pose.spin_axis;
  steerAndCamber(road_spin, g.side_sign, c.delta_road, c.gamma_road);
  c.toe = -g.side_sign * c.delta_chassis;

  const Vector3<T> kingpin = (pose.uca_ball - pose.lca_ball).normalized();
  c.caster = atan2(-kingpin.x(), kingpin.z());
  c.kingpin_inclination = atan2(-g.side_sign * kingpin.y(), kingpin.z());

  const Vector3<T> normal = Vector3<T>::UnitZ();
  const Vector3<T> up_in_wheel_plane =
      (normal - normal.dot(pose.spin_axis) * pose.spin_axis).normalized();
  const Vector3<T> contact = pose.wheel_centre - g.tyre_radius * up_in_wheel_plane;
  const Vector3<T> kingpin_on_ground =
      pose.lca_ball + kingpin * ((contact.z() - pose.lca_ball.z()) / kingpin.z());
  const Vector3<T> heading_x = pose.spin_axis.cross(normal).normalized();
  const Vector3<T> heading_y = normal.cross(heading_x);
  const Vector3<T> offset = contact - kingpin_on_ground;
  c.scrub_radius = g.side_sign * offset.dot(heading_y);
  c.trail = -offset.dot(heading_x);

  c.wheel_centre = pose.wheel_centre;
  c.wheel_centre_travel = pose.wheel_centre.z() - g.wheel_centre.z();
  return c;
}

// Compiled once, in characteristics.cpp, for the scalars CornerSolver::solve is compiled for.
extern template CornerCharacteristics<double> characteristics(const CornerGeometry&,
                                                              const CornerPose<double>&, double);
extern template CornerCharacteristics<ceres::Jet<double, 2>> characteristics(
    const CornerGeometry&, const CornerPose<ceres::Jet<double, 2>>&, double);

}  // namespace steercal

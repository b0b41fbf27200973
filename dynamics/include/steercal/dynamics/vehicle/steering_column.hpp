#pragma once
// The laws of torque mode's steering column (docs/vehicle-models.md, "Steering system"),
// shared by the force element and the output channels: the torsion bar between the steering
// wheel and the pinion, the power assist's boost on its torque, and the rack's smoothed
// Coulomb friction.

#include <cmath>

#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::dynamics {

struct SteeringColumnLaw {
  /// The rack speed over which the friction rises to its Coulomb level (tanh): slow enough
  /// that a steady hold is held, fast enough that the friction's slope F/v stays within a
  /// millisecond step's reach for any rack (docs/vehicle-models.md).
  static constexpr double kFrictionSpeed = 5e-3;  // m/s
  SteeringColumnSpec spec;

  /// The torsion bar's torque, N·m, at a twist (steering wheel minus pinion, rad) and its rate:
  /// the torque the driver feels, and the steering wheel's load.
  double torsionBarTorque(double twist, double twist_rate) const {
    return spec.torsion_bar_stiffness * twist + spec.torsion_bar_damping * twist_rate;
  }
  /// The torque on the pinion: the torsion bar's and the assist's boost of it.
  double pinionTorque(double torsion_bar_torque) const {
    return (1.0 + spec.power_assist_gain) * torsion_bar_torque;
  }
  /// The friction force on the rack, N, at its speed relative to the chassis.
  double rackFriction(double rack_speed) const {
    return -spec.rack_friction * std::tanh(rack_speed / kFrictionSpeed);
  }
  /// The torsion bar's stored energy, J.
  double energy(double twist) const { return 0.5 * spec.torsion_bar_stiffness * twist * twist; }
};

}  // namespace steercal::dynamics

#pragma once
// Mechanical energy of the system at the motion last computed, for conservation checks.

#include "steercal/dynamics/mbs/kinematics.hpp"

namespace steercal::dynamics {

/// Σ ½ m v_c² + ½ ωᵀ I ω over the bodies.
inline double kineticEnergy(const Model& model, const std::vector<BodyMotion<double>>& bodies) {
  double energy = 0.0;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const Body& body = model.bodies()[k];
    const BodyMotion<double>& b = bodies[k];
    const Vec3 v = b.velocity + b.omega.cross(b.rotation * body.com);
    const Mat3 inertia = b.rotation * body.inertia * b.rotation.transpose();
    energy += 0.5 * body.mass * v.squaredNorm() + 0.5 * b.omega.dot(inertia * b.omega);
  }
  return energy;
}

/// −Σ m g·c over the bodies (zero at the ground origin).
inline double gravitationalEnergy(const Model& model,
                                  const std::vector<BodyMotion<double>>& bodies) {
  double energy = 0.0;
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const Vec3 c = bodies[k].origin + bodies[k].rotation * model.bodies()[k].com;
    energy -= model.bodies()[k].mass * model.gravity.dot(c);
  }
  return energy;
}

}  // namespace steercal::dynamics

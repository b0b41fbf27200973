#pragma once
// Force elements (docs/forces.md): springs, dampers, anti-roll bars, tyres and drives plug into
// the equations of motion through this one interface. An element reads the system's motion
// and adds loads: forces and torques on bodies (BodyLoad, at the centre of mass, ground
// frame) and generalized forces on coordinates. Gravity is not an element; assembleKane adds
// it from Model::gravity.
//
// Elements are templates on the scalar type like the rest of the core, and are constant
// during a simulation: per-evaluation data is the caller's, never the element's.

#include <functional>
#include <memory>
#include <vector>

#include "steercal/dynamics/mbs/evaluation_inputs.hpp"
#include "steercal/dynamics/mbs/kane.hpp"

namespace steercal::dynamics {

/// What an element sees: the model, every body's motion, the full q and q̇, the time, and
/// the evaluation's inputs u and auxiliary states z (evaluation_inputs.hpp).
template <typename T>
struct ForceInput {
  const Model& model;
  const std::vector<BodyMotion<T>>& bodies;
  const VectorX<T>& q;
  const VectorX<T>& qd;
  double t;
  EvaluationInputs inputs;
};

/// Where an element writes: one load per body and one generalized force per coordinate,
/// both accumulated (every element adds to what is there), and the rates ẋ of the
/// first-order states it owns (evaluation_inputs.hpp), one per state of the evaluation's x.
template <typename T>
struct ForceOutput {
  std::vector<BodyLoad<T>>& loads;
  VectorX<T>& generalized;
  VectorX<T>& state_rates;
};

template <typename T>
class ForceElement {
 public:
  virtual ~ForceElement() = default;
  /// Adds this element's loads at the given motion. Must not allocate, so that the
  /// right-hand side stays allocation-free.
  virtual void apply(const ForceInput<T>& in, ForceOutput<T>& out) const = 0;
  /// The element's stored (potential) energy, for conservation checks; zero if it stores
  /// none or is not conservative.
  virtual double potentialEnergy(const ForceInput<T>& in) const {
    (void)in;
    return 0.0;
  }
};

template <typename T>
using ForceElements = std::vector<std::shared_ptr<const ForceElement<T>>>;

/// Position and velocity, ground frame, of a point fixed in a body (or the ground), without
/// the partial velocities that pointMotion computes.
template <typename T>
void pointPositionVelocity(const std::vector<BodyMotion<T>>& bodies, const BodyPoint& point,
                           Vector3<T>& position, Vector3<T>& velocity) {
  if (point.body == kGround) {
    position = point.point.template cast<T>();
    velocity.setZero();
    return;
  }
  const BodyMotion<T>& b = bodies[static_cast<std::size_t>(point.body)];
  const Vector3<T> rho = b.rotation * point.point.template cast<T>();
  position = b.origin + rho;
  velocity = b.velocity + b.omega.cross(rho);
}

/// A spring and a damper acting along the line between two body points (a coil-over, or a
/// rear spring or damper): tension = stiffness·(length − free_length) + damping·(d length/dt)
/// + preload. It pulls the points together when the tension is positive.
template <typename T>
class PointToPointSpringDamper final : public ForceElement<T> {
 public:
  PointToPointSpringDamper(BodyPoint end_a, BodyPoint end_b, double stiffness, double damping,
                           double free_length, double preload = 0.0)
      : a_(end_a),
        b_(end_b),
        stiffness_(stiffness),
        damping_(damping),
        free_length_(free_length),
        preload_(preload) {}

  void apply(const ForceInput<T>& in, ForceOutput<T>& out) const override {
    Vector3<T> pa, va, pb, vb;
    pointPositionVelocity(in.bodies, a_, pa, va);
    pointPositionVelocity(in.bodies, b_, pb, vb);
    const Vector3<T> d = pb - pa;
    const T length = d.norm();
    const Vector3<T> unit = d / length;
    const T rate = unit.dot(vb - va);
    const T tension = T(stiffness_) * (length - T(free_length_)) + T(damping_) * rate + T(preload_);
    addPointForce(in.model, in.bodies, b_, Vector3<T>(-tension * unit), out.loads);
    addPointForce(in.model, in.bodies, a_, Vector3<T>(tension * unit), out.loads);
  }

  double potentialEnergy(const ForceInput<T>& in) const override {
    Vector3<T> pa, va, pb, vb;
    pointPositionVelocity(in.bodies, a_, pa, va);
    pointPositionVelocity(in.bodies, b_, pb, vb);
    const double stretch = scalarValue(T((pb - pa).norm())) - free_length_;
    return 0.5 * stiffness_ * stretch * stretch + preload_ * stretch;
  }

 private:
  BodyPoint a_, b_;
  double stiffness_, damping_, free_length_, preload_;
};

/// A torsional spring and damper on Δq = q[first] − gain·q[second] (the front anti-roll bar
/// on the two LCA angles, gain −1 when the two angles are bump-positive on opposite senses);
/// second = -1 makes it act on q[first] alone. Generalized force τ = −(k·(Δq − Δq₀) + c·Δq̇)
/// on q[first], and −gain·τ on q[second].
template <typename T>
class CoordinateSpringDamper final : public ForceElement<T> {
 public:
  CoordinateSpringDamper(int first, int second, double stiffness, double damping,
                         double neutral = 0.0, double gain = 1.0)
      : first_(first),
        second_(second),
        stiffness_(stiffness),
        damping_(damping),
        neutral_(neutral),
        gain_(gain) {}

  void apply(const ForceInput<T>& in, ForceOutput<T>& out) const override {
    const T difference =
        in.q[first_] - (second_ >= 0 ? T(gain_) * in.q[second_] : T(0.0)) - T(neutral_);
    const T rate = in.qd[first_] - (second_ >= 0 ? T(gain_) * in.qd[second_] : T(0.0));
    const T torque = -(T(stiffness_) * difference + T(damping_) * rate);
    out.generalized[first_] += torque;
    if (second_ >= 0) out.generalized[second_] -= T(gain_) * torque;
  }

  double potentialEnergy(const ForceInput<T>& in) const override {
    const double difference = scalarValue(in.q[first_]) -
                              (second_ >= 0 ? gain_ * scalarValue(in.q[second_]) : 0.0) - neutral_;
    return 0.5 * stiffness_ * difference * difference;
  }

 private:
  int first_, second_;
  double stiffness_, damping_, neutral_, gain_;
};

/// Any callable as an element, for one-off loads in tests and tools.
template <typename T>
class ForceCallback final : public ForceElement<T> {
 public:
  using Function = std::function<void(const ForceInput<T>&, ForceOutput<T>&)>;
  explicit ForceCallback(Function f) : f_(std::move(f)) {}
  void apply(const ForceInput<T>& in, ForceOutput<T>& out) const override { f_(in, out); }

 private:
  Function f_;
};

}  // namespace steercal::dynamics

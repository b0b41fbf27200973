#pragma once
// A tyre as a force element: one tyre law (tyre_laws.hpp) on a wheel body. The forces act
// at the contact point on the road, the rolling-mode longitudinal force at the wheel
// centre (tyre_forces.hpp).

#include <utility>
#include <variant>

#include "steercal/dynamics/mbs/force_element.hpp"
#include "steercal/dynamics/vehicle/tyre_forces.hpp"
#include "steercal/dynamics/vehicle/tyre_laws.hpp"

namespace steercal::dynamics {

template <typename T>
class Tyre final : public ForceElement<T> {
 public:
  /// `state`: in slip mode, the index in the first-order states x of the contact patch's
  /// longitudinal deflection (evaluation_inputs.hpp); -1 in rolling mode. An evaluation
  /// without it (the static setup) sees the patch undeflected.
  Tyre(TyreLaw law, int wheel_body, int spin_coordinate, const Vec3& spin_axis_in_body,
       LongitudinalMode mode, int state = -1)
      : law_(std::move(law)),
        body_(wheel_body),
        spin_coordinate_(spin_coordinate),
        axis_(spin_axis_in_body),
        mode_(mode),
        state_(state) {}

  TyreForces<T> evaluate(const ForceInput<T>& in) const {
    const BodyMotion<T>& wheel = in.bodies[static_cast<std::size_t>(body_)];
    const Vector3<T> s = wheel.rotation * axis_.template cast<T>();
    const T spin_rate = in.qd[spin_coordinate_];
    const Vector3<T> carrier_omega = wheel.omega - spin_rate * s;
    const T patch =
        hasState(in.inputs.x.size()) ? T(in.inputs.x[static_cast<std::size_t>(state_)]) : T(0.0);
    return std::visit(
        [&](const auto& law) {
          return law.forces(mode_, wheel.origin, s, wheel.velocity, carrier_omega, spin_rate,
                            patch);
        },
        law_);
  }

  void apply(const ForceInput<T>& in, ForceOutput<T>& out) const override {
    const TyreForces<T> f = evaluate(in);
    if (hasState(static_cast<std::size_t>(out.state_rates.size())))
      out.state_rates[state_] = f.patch_deflection_rate;
    if (!(f.fz > T(0.0))) return;
    const BodyMotion<T>& wheel = in.bodies[static_cast<std::size_t>(body_)];
    // Loads are taken about the wheel body's centre of mass.
    const Vector3<T> com =
        wheel.origin +
        wheel.rotation * in.model.bodies()[static_cast<std::size_t>(body_)].com.template cast<T>();
    Vector3<T> force, torque;
    tyreWrench(f, mode_, com, force, torque);
    BodyLoad<T>& load = out.loads[static_cast<std::size_t>(body_)];
    load.force += force;
    load.torque += torque;
  }

  /// The radial spring's energy, ½·k·Δ² while in contact.
  double potentialEnergy(const ForceInput<T>& in) const override {
    const double deflection = scalarValue(evaluate(in).deflection);
    if (!(deflection > 0.0)) return 0.0;
    return std::visit([&](const auto& law) { return law.radialEnergy(deflection); }, law_);
  }

 private:
  bool hasState(std::size_t count) const {
    return state_ >= 0 && static_cast<std::size_t>(state_) < count;
  }
  TyreLaw law_;
  int body_, spin_coordinate_;
  Vec3 axis_;
  LongitudinalMode mode_;
  int state_;
};

}  // namespace steercal::dynamics

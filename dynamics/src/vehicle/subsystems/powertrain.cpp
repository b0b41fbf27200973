#include "powertrain.hpp"

#include <cmath>

#include "steercal/dynamics/vehicle/powertrain_law.hpp"

namespace steercal::dynamics {
namespace {

/// The engine's speed ω_e advances by J_e·ω̇_e = T_engine − T_clutch. The driven axle's
/// torque goes half to each wheel (an open differential) about its spin axis, and its
/// reaction to the chassis, where the engine and gearbox are mounted.
class Powertrain final : public ForceElement<double> {
 public:
  Powertrain(const VehicleModel& vehicle, const PowertrainSpec& spec)
      : vehicle_(vehicle), law_{spec} {
    std::size_t n = 0;
    for (const WheelIndices& w : vehicle.wheels)
      if (w.front == spec.front_wheel_drive) driven_[n++] = w;
    chassis_ = vehicle.chassis;
  }

  void apply(const ForceInput<double>& in, ForceOutput<double>& out) const override {
    // The static setup has no engine state: the car rests with its clutch open.
    if (in.inputs.x.size() <= static_cast<std::size_t>(kEngineSpeedState)) return;
    const double spin = drivenWheelSpin(vehicle_, law_.spec.front_wheel_drive, in.qd);
    const PowertrainLaw::Torques t =
        law_.evaluate(in.inputs.u[kThrottleInput], static_cast<int>(in.inputs.u[kGearInput]),
                      in.inputs.x[kEngineSpeedState], spin);
    out.state_rates[kEngineSpeedState] = (t.engine - t.clutch) / law_.spec.engine.inertia;
    if (t.wheels == 0.0) return;
    for (const WheelIndices& w : driven_) {
      const BodyMotion<double>& wheel = in.bodies[static_cast<std::size_t>(w.body)];
      const Vec3 torque = 0.5 * t.wheels * (wheel.rotation * w.spin_axis_in_body);
      out.loads[static_cast<std::size_t>(w.body)].torque += torque;
      out.loads[static_cast<std::size_t>(chassis_)].torque -= torque;
    }
  }

 private:
  const VehicleModel& vehicle_;
  PowertrainLaw law_;
  std::array<WheelIndices, 2> driven_{};
  int chassis_ = 0;
};

}  // namespace

void addPowertrain(const VehicleSpec& spec, const VehicleModel& vehicle,
                   ForceElements<double>& elements) {
  if (spec.powertrain) elements.push_back(std::make_shared<Powertrain>(vehicle, *spec.powertrain));
}

}  // namespace steercal::dynamics

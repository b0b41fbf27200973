#include "brakes.hpp"

#include <cmath>

namespace steercal::dynamics {
namespace {

/// Each wheel's brake (docs/forces.md), on its spin coordinate, so that the reaction acts on
/// its carrier: τ = −b·T_max·tanh(ω/ω₀), b the brake input and ω the spin relative to the
/// carrier. The tanh is Coulomb friction smoothed within ω₀ of standstill, so that a braked
/// wheel stops and stays stopped without chattering; ω₀ keeps the wheel's time constant
/// I·ω₀/T_max above a millisecond for the bundled cars.
class Brakes final : public ForceElement<double> {
 public:
  Brakes(const VehicleModel& vehicle, const BrakeSpec& spec) {
    for (std::size_t k = 0; k < 4; ++k) {
      spin_[k] = vehicle.wheels[k].spin_coordinate;
      max_torque_[k] = vehicle.wheels[k].front ? spec.front_max_torque : spec.rear_max_torque;
    }
  }
  void apply(const ForceInput<double>& in, ForceOutput<double>& out) const override {
    const double b = in.inputs.u.size() > kBrakeInput ? in.inputs.u[kBrakeInput] : 0.0;
    if (b == 0.0) return;
    for (std::size_t k = 0; k < 4; ++k)
      out.generalized[spin_[k]] -=
          b * max_torque_[k] * std::tanh(in.qd[spin_[k]] / kBrakeStandstillSpin);
  }

 private:
  std::array<int, 4> spin_{};
  std::array<double, 4> max_torque_{};
};

}  // namespace

void addBrakes(const VehicleSpec& spec, const VehicleModel& vehicle,
               ForceElements<double>& elements) {
  if (spec.brakes) elements.push_back(std::make_shared<Brakes>(vehicle, *spec.brakes));
}

}  // namespace steercal::dynamics

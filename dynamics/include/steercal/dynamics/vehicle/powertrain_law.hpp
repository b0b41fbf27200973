#pragma once
// The powertrain's laws (docs/forces.md, "Powertrain"), shared by its force element and the
// output channels: the engine's torque at a throttle and speed, with its idle governor, rev
// limiter and friction; the automatic launch clutch; the gearbox, final drive and open
// differential.

#include <algorithm>
#include <cmath>

#include "steercal/common/linear_table.hpp"
#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::dynamics {

struct PowertrainLaw {
  /// The clutch's smoothed Coulomb slip speed: its slope capacity/ω_s with the wheels'
  /// inertia behind it (a wheel spinning up) stays within a millisecond step's reach. At
  /// the reference engine's peak torque a fully engaged clutch slips 16 rad/s (150 rpm), as
  /// a locked-up torque converter slips.
  static constexpr double kClutchSlipSpeed = 30.0;  // rad/s
  /// The idle governor opens the throttle fully this far below idle.
  static constexpr double kGovernorBand = 100.0 * 2.0 * 3.141592653589793 / 60.0;  // rad/s
  /// The rev limiter cuts the torque to nothing this far above the limiting speed.
  static constexpr double kLimiterBand = 100.0 * 2.0 * 3.141592653589793 / 60.0;  // rad/s

  PowertrainSpec spec;

  struct Torques {
    double engine = 0.0;  // N·m on the crankshaft: combustion less friction
    double clutch = 0.0;  // N·m through the clutch, engine to gearbox
    double wheels = 0.0;  // N·m to the driven axle, shared equally by its two wheels
  };

  /// The overall ratio of gear `gear` (1 first, 0 neutral, -1 reverse) with the final drive:
  /// the gearbox input speed over the driven wheels' mean spin.
  double overallRatio(int gear) const {
    const GearboxSpec& g = spec.gearbox;
    const double box = gear > 0   ? g.ratios[static_cast<std::size_t>(gear - 1)]
                       : gear < 0 ? -g.reverse_ratio
                                  : 0.0;
    return box * g.final_drive;
  }

  /// The automatic schedule's next gear from `gear` at the driven wheels' mean spin: one up
  /// when the engine would turn above shift_up_speed in it, one down below shift_down_speed.
  int scheduledGear(int gear, double wheel_spin) const {
    const GearboxSpec& g = spec.gearbox;
    const double engine = overallRatio(gear) * wheel_spin;
    if (engine > g.shift_up_speed && gear < static_cast<int>(g.ratios.size())) return gear + 1;
    if (engine < g.shift_down_speed && gear > 1) return gear - 1;
    return gear;
  }

  /// The full-throttle torque at engine speed ω (linear in the table, held beyond its ends),
  /// cut by the rev limiter above the limiting speed.
  double fullLoadTorque(double engine_speed) const {
    const EngineSpec& e = spec.engine;
    return linearAt(e.speeds, e.torques, engine_speed).value *
           std::clamp(1.0 - (engine_speed - e.limit_speed) / kLimiterBand, 0.0, 1.0);
  }

  /// The launch clutch's capacity, N·m, at the engine's speed: a smoothstep from nothing at
  /// engage_speed to all of it at engaged_speed.
  double clutchCapacity(double engine_speed) const {
    const ClutchSpec& c = spec.clutch;
    const double s =
        std::clamp((engine_speed - c.engage_speed) / (c.engaged_speed - c.engage_speed), 0.0, 1.0);
    return c.capacity * s * s * (3.0 - 2.0 * s);
  }

  /// The torques at a throttle ∈ [0, 1], gear, engine speed and the driven wheels' mean spin.
  Torques evaluate(double throttle, int gear, double engine_speed, double wheel_spin) const {
    const EngineSpec& e = spec.engine;
    // The idle governor's demand rises to full as the engine falls a band below idle; the
    // engine delivers the larger of it and the driver's.
    const double governor = std::clamp((e.idle_speed - engine_speed) / kGovernorBand, 0.0, 1.0);
    const double demand = std::max(throttle, governor);
    Torques t;
    t.engine = demand * fullLoadTorque(engine_speed) -
               (1.0 - demand) * e.friction_torque * std::tanh(engine_speed / kGovernorBand);
    const double ratio = overallRatio(gear);
    if (ratio == 0.0) return t;
    const double input_speed = ratio * wheel_spin;
    t.clutch =
        clutchCapacity(engine_speed) * std::tanh((engine_speed - input_speed) / kClutchSlipSpeed);
    // The gears lose (1 − η) of the power whichever way it flows.
    const bool driving = t.clutch * input_speed >= 0.0;
    const double efficiency = spec.gearbox.efficiency;
    t.wheels = t.clutch * ratio * (driving ? efficiency : 1.0 / efficiency);
    return t;
  }
};

}  // namespace steercal::dynamics

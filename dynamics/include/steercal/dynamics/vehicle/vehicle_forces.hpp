#pragma once
// The applied forces of a vehicle model (docs/forces.md), as force elements of the core: front
// coil-overs (spring and damper, chassis to LCA), rear springs and dampers (chassis to
// axle), the front anti-roll bar on the two LCA angles, bump stops where the vehicle file
// has them (one-sided springs on the spring lengths), four tyres, and an optional speed-hold
// drive. Gravity comes from the model.

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "steercal/dynamics/mbs/embedding.hpp"
#include "steercal/dynamics/vehicle/powertrain_law.hpp"
#include "steercal/dynamics/vehicle/tyre.hpp"
#include "steercal/dynamics/vehicle/vehicle_model.hpp"

namespace steercal::dynamics {

/// Spring tensions at design position, N (negative: the springs push), by side. The static
/// setup computes them (docs/forces.md: preloads are computed, not typed in).
struct SpringPreloads {
  std::array<double, 2> front{}, rear{};
};

/// A PI controller on the chassis's forward speed, driving the front wheels with a force at
/// their centres along their heading. Its integral ∫(target − V) dt, m, is the auxiliary
/// state z[kSpeedHoldIntegral] of the simulation (IntegrationState::z), which the integrator
/// advances by Δt·integralRate(V) per step, V held from the step's start: the discrete
/// update of a sampled controller, as the output reproduces to the last digit.
struct SpeedHold {
  double target = 0.0;             // m/s
  double proportional_gain = 0.0;  // N per m/s
  double integral_gain = 0.0;      // N per m
  double force(double speed, double integral) const {
    return proportional_gain * (target - speed) + integral_gain * integral;
  }
  double integralRate(double speed) const { return target - speed; }
};

/// The speed hold's integral in the auxiliary states z, and their count with a speed hold.
inline constexpr int kSpeedHoldIntegral = 0;
inline constexpr int kSpeedHoldStateCount = 1;
/// The brakes' smoothing of Coulomb friction, ω₀ of τ = −b·T_max·tanh(ω/ω₀): 0.6 m/s at a
/// 0.3 m wheel (docs/forces.md).
inline constexpr double kBrakeStandstillSpin = 2.0;  // rad/s

/// Slip mode's first-order states x: the four tyres' contact-patch deflections, m, by
/// WheelPosition (tyre_fiala.hpp).
inline constexpr int kTyreStateCount = 4;
/// With the powertrain, the engine's speed, rad/s, follows them.
inline constexpr int kEngineSpeedState = kTyreStateCount;

struct ForceOptions {
  LongitudinalMode longitudinal = LongitudinalMode::Rolling;
  std::optional<SpeedHold> speed_hold;  // none: coasting
  bool powertrain = false;              // the vehicle file's, driven by the throttle and gear
  bool brakes = false;                  // the vehicle file's, driven by the brake input
};

struct VehicleForces {
  std::array<std::shared_ptr<const Tyre<double>>, 4> tyres;  // by WheelPosition
  ForceElements<double> elements;                            // all of them, tyres included
  std::optional<PowertrainLaw> powertrain;                   // when it drives, its laws
};

/// Throws std::invalid_argument in slip mode when a tyre section has no
/// longitudinal_relaxation_length, naming it.
VehicleForces makeVehicleForces(const VehicleSpec& spec, const VehicleModel& vehicle,
                                const SpringPreloads& preloads, const ForceOptions& options = {});

/// The mean spin of the driven axle's wheels (front or rear), rad/s, from the full q̇: what an
/// open differential turns at.
double drivenWheelSpin(const VehicleModel& vehicle, bool front_axle, const Eigen::VectorXd& qd);

/// The chassis's centre-of-mass velocity along its own x axis, m/s.
double forwardSpeed(const VehicleModel& vehicle, const std::vector<BodyMotion<double>>& bodies);

}  // namespace steercal::dynamics

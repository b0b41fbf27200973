#pragma once
// The linear reference model of paper Fig. 2 (docs/vehicle-models.md): a bicycle model with lateral
// velocity v and yaw rate r at forward speed V,
//   M·(v̇ + V·r) = F_f + F_r,   I_zz·ṙ = a·F_f − b·F_r,
//   F_f = −C_f·((v + a·r)/V − δ),   F_r = −C_r·(v − b·r)/V,
// with δ = (dδ/dr)·r_rack the steer angle of both front wheels. The cornering stiffnesses
// are the tyre model's linear term at the static wheel loads (two tyres per axle), the
// steer gain dδ/dr is the kinematic sweep's at design (mean of the two wheels), and without
// speed hold V falls by rolling resistance alone, V̇ = −f_r·g. It has no roll: the roll,
// pitch and travel channels are zero and its tyre loads are the static ones.

#include "steercal/dynamics/vehicle/simulation.hpp"

namespace steercal::dynamics {

struct LinearModelParameters {
  double mass = 0.0;                                   // kg, the whole car
  double yaw_inertia = 0.0;                            // kg·m² about the centre of mass
  double front_distance = 0.0, rear_distance = 0.0;    // a, b: centre of mass to the axles, m
  double front_cornering = 0.0, rear_cornering = 0.0;  // C_f, C_r per axle, N/rad
  double steer_gain = 0.0;                             // dδ/dr at design, rad/m
  double rolling_resistance = 0.0;
  std::array<double, 4> wheel_load{};  // static, N
};

LinearModelParameters linearModelParameters(const VehicleSpec& spec);

/// The largest RK4 step that is stable for the lateral dynamics at `speed` (m/s): the
/// largest h with |R(hλ)| ≤ 1 for both eigenvalues λ of the 2×2 system matrix, where
/// R(z) = 1 + z + z²/2 + z³/6 + z⁴/24 is RK4's amplification factor.
double largestStableLinearStep(const LinearModelParameters& p, double speed);

/// Fixed-step RK4 at options.dt (the adaptive choice uses 1 ms steps); the output channels
/// of simulate(). A step beyond largestStableLinearStep at the run's lowest speed is
/// refused (std::invalid_argument): the run would otherwise give plausible-looking nonsense.
/// With a `sink`, the rows go to it and the result holds none.
SimulationResult simulateLinear(const VehicleSpec& spec, const Maneuver& maneuver,
                                const SimulationOptions& options, const RowSink& sink = {});

}  // namespace steercal::dynamics

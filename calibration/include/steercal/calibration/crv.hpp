#pragma once
// C_r(V), the speed-dependent steer correction of eq. 19 (paper §4–5, docs/calibration.md): at each
// speed of a list, the constant C_r that makes Model 4 with eq. 19 match Model 1 best on the
// same rack input (least squares on yaw rate and lateral acceleration), then the cubic
// C_r(V) = c0 + c1·V + c2·V² + c3·V³ (V in m/s) through those points, both with Ceres.
//
// −C_r·g(r) changes the steer gain ∂δ/∂r by −C_r, so a C_r of the gain's sign takes steer
// angle away (Model 4 oversteers without it, as the paper's did, whose +r steered left) and
// the other sign adds it (Model 4 understeers). Either sign is fitted the same way.

#include <array>
#include <string>
#include <vector>

#include "steercal/calibration/steering_set.hpp"
#include "steercal/dynamics/vehicle/simulation.hpp"

namespace steercal::calibration {

struct CrvOptions {
  std::vector<double> speeds_kph{40, 60, 80, 100, 120, 140};
  /// Scale the maneuver's steering input at each speed so that Model 1's steady lateral
  /// acceleration is `lateral_acceleration` (within 3 %; the kinematic (V_maneuver / V)²
  /// first, then corrected on Model 1's runs, halved if a run fails); otherwise use the
  /// input as is. C_r corrects the linear-range steer response, so the default level is a
  /// linear-range one; 0 holds Model 1's own level on the maneuver as written.
  bool hold_lateral_acceleration = true;
  double lateral_acceleration = 3.0;  // m/s²
  dynamics::SimulationOptions simulation{dynamics::IntegratorKind::RungeKutta4, 0.01};
  double max_abs_cr = 50.0;  // rad/m, the per-speed search's bound
};

struct CrvPoint {
  double speed_kph = 0.0, speed_mps = 0.0;
  double input_scale = 1.0;  // the steering input's factor at this speed
  double cr = 0.0;           // rad/m, best constant C_r at this speed
  double cubic_cr = 0.0;     // the fitted cubic there
  // RMS error over the reference's peak, Model 4 against Model 1.
  double yaw_error_uncorrected = 0.0, ay_error_uncorrected = 0.0;
  double yaw_error_corrected = 0.0, ay_error_corrected = 0.0;  // with the cubic C_r(V)
  double steady_yaw_gain_error_uncorrected = 0.0;              // Model 4 / Model 1 − 1, last 20 %
  int model4_runs = 0;
  // Warnings of the uncorrected Model 4 run leaving its functions' validity ranges: C_r at
  // this speed is then fitted on extrapolated functions.
  long model4_range_warnings = 0;
};

struct CrvResult {
  std::vector<CrvPoint> points;
  std::array<double, 4> c{};                                  // c0..c3 of C_r(V), V in m/s
  double cubic_rms_residual = 0.0, cubic_max_residual = 0.0;  // rad/m, cubic against the points
  std::string tendency;  // what the uncorrected Model 4 does at the reference speed, in words
};

/// The maneuver at another initial speed, with its steering input scaled (name and source
/// say so).
dynamics::Maneuver maneuverAtSpeed(const dynamics::Maneuver& maneuver, double speed_kph,
                                   double input_scale);

/// Fits C_r(V) for Model 4 with the eq. 19 set `eq19` (its current correction is ignored).
CrvResult fitCrv(const VehicleSpec& spec, const SteeringSet& eq19,
                 const dynamics::Maneuver& maneuver, const CrvOptions& options);

}  // namespace steercal::calibration

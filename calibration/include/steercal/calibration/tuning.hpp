#pragma once
// Tuning Model 4 against Model 1 with NLopt (paper §5, docs/calibration.md). The free parameters
// are scale factors on the roll-dependent terms of eq. 20, one per group and target, on both wheels
// alike:
//   p1: the p_j1 (terms in z^j·φ),    p2: the p_j2 (z^j·φ²),
//   q1: the q_j1 (terms in z^j·r·φ),  q2: the q_j2 (z^j·r·φ²),
// for δ and for γ: eight in all, each within [scale_min, scale_max], starting at 1.
// The objective, over a training set of maneuvers (each run in parallel), is
//   J = mean over maneuvers of the weighted RMS error (response_error.hpp)
//       + oscillation_weight · mean over maneuvers of the roll-rate oscillation excess.
// subject to: on every training and held-out maneuver, the tuned set's RMS errors of ay and of
// the yaw rate are no larger than the untuned set's. Tuning may trade roll for nothing the
// driver feels first (docs/calibration.md, "Never roll for yaw").
// COBYLA (local, derivative-free), which takes the constraints itself, by default; BOBYQA
// (local), DIRECT-L or CRS2 (global) under NLopt's augmented Lagrangian. Whatever the
// algorithm, the result is the best point found that meets the constraints (the untuned set at
// worst). Runs are deterministic: CRS2's random numbers come from the seed.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "steercal/calibration/response_error.hpp"
#include "steercal/calibration/steering_set.hpp"
#include "steercal/common/enum_names.hpp"

namespace steercal::calibration {

enum class TuningAlgorithm { Cobyla, Bobyqa, DirectL, Crs2 };
inline constexpr EnumNames<TuningAlgorithm, 4> kTuningAlgorithmNames{
    {{"cobyla", TuningAlgorithm::Cobyla},
     {"bobyqa", TuningAlgorithm::Bobyqa},
     {"direct-l", TuningAlgorithm::DirectL},
     {"crs2", TuningAlgorithm::Crs2}}};
const char* tuningAlgorithmName(TuningAlgorithm algorithm);  // cobyla, bobyqa, direct-l, crs2

/// The channels the tuning must not make worse, kTunedChannels indices: ay and yaw rate.
inline constexpr std::array<std::size_t, 2> kGuardedChannels = {0, 1};

struct TuningOptions {
  TuningAlgorithm algorithm = TuningAlgorithm::Cobyla;
  int max_evaluations = 120;
  unsigned seed = 1;
  ChannelWeights weights;
  double oscillation_cutoff_hz = 4.0;
  double oscillation_weight = 1.0;
  double scale_min = -1.0, scale_max = 3.0;
  /// Also tune a constant C_r, rad/m, of eq. 19's −C_r·g(r) on both δ functions, within
  /// [cr_min, cr_max] (parameter delta.cr, starting at 0): it corrects the steer gain itself,
  /// which the roll terms can only trade against roll.
  bool tune_cr = false;
  double cr_min = -20.0, cr_max = 20.0;
  /// Also tune Model 4's front anti-roll bar (parameter front_arb.scale, a factor in
  /// [0, anti_roll_bar_scale_max] on the set's or the vehicle file's stiffness, starting at
  /// 1): roll stiffness, which reaches roll without going through the tyre forces. The tuned
  /// stiffness is stored in the set's files (vehicle_parameters).
  bool tune_front_anti_roll_bar = false;
  double anti_roll_bar_scale_max = 4.0;
  dynamics::SimulationOptions simulation{dynamics::IntegratorKind::RungeKutta4, 0.01};
  /// Called after every objective evaluation: the count, the best objective so far, seconds.
  std::function<void(int evaluations, double best, double seconds)> progress;
};

/// The parameter names, in order: delta.p1 … gamma.q2, then delta.cr and front_arb.scale
/// when they are tuned.
std::vector<std::string> tuningParameterNames(bool with_cr = false,
                                              bool with_anti_roll_bar = false);
/// Checks that every maneuver's duration is a whole number of steps `dt` (the error
/// measures need uniform samples); throws std::invalid_argument naming the maneuver.
void checkWholeSteps(const std::vector<dynamics::Maneuver>& maneuvers, double dt);

/// The set with the eight scale factors applied and, given a ninth parameter, C_r = that
/// constant on both δ functions.
SteeringSet scaledRollTerms(const SteeringSet& eq20, const std::vector<double>& scales);
/// The set at the parameters `x` (tuningParameterNames order): scaledRollTerms, and the
/// front anti-roll bar at x's last value times `anti_roll_bar` (N·m/rad) when it is tuned.
SteeringSet tunedSet(const SteeringSet& eq20, const std::vector<double>& x,
                     const TuningOptions& options, double anti_roll_bar);

/// Model 1's runs of the maneuvers, the fixed side of every comparison.
struct ReferenceRuns {
  std::vector<dynamics::Maneuver> maneuvers;
  std::vector<dynamics::SimulationResult> model1;
};
ReferenceRuns referenceRuns(const VehicleSpec& spec,
                            const std::vector<dynamics::Maneuver>& maneuvers,
                            const dynamics::SimulationOptions& options);

struct Evaluation {
  double objective = 0.0;
  std::vector<ResponseError> cases;   // per maneuver (zeros where the run failed)
  std::vector<std::string> failures;  // per maneuver: empty, or why its run stopped
  bool failed = false;                // some run stopped (diverged): objective is a penalty (1000;
                                      // inside tuneModel4, 10× the untuned objective)
  std::string failure;                // all the failures, one per line
};
/// J for a set, all maneuvers in parallel.
Evaluation evaluateModel4(const VehicleSpec& spec, const SteeringSet& set,
                          const ReferenceRuns& references, const TuningOptions& options);

struct TuningResult {
  std::vector<std::string> parameter_names;
  std::vector<double> before, after;  // the scale factors (and C_r, rad/m)
  Evaluation untuned, tuned;
  Evaluation holdout_untuned, holdout_tuned;  // no cases without held-out maneuvers
  /// The parameters that ended on a bound of theirs.
  std::vector<std::string> on_bounds;
  /// The constraints that hold the result: "ay on step steer ...", each at its untuned error.
  std::vector<std::string> active_constraints;
  int evaluations = 0, failed_evaluations = 0;
  double seconds = 0.0;
  std::string termination;  // NLopt's result
  SteeringSet functions;    // the tuned set
};

/// Tunes on `training`, under the constraints on `training` and `holdout` (which may be empty).
TuningResult tuneModel4(const VehicleSpec& spec, const SteeringSet& eq20,
                        const ReferenceRuns& training, const TuningOptions& options,
                        const ReferenceRuns& holdout = {});

}  // namespace steercal::calibration

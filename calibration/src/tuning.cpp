#include "steercal/calibration/tuning.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>

#include "steercal/common/worker_pool.hpp"

namespace steercal::calibration {
namespace {

constexpr int kParameters = 8;
/// The objective of an evaluation whose run failed: worse than any honest match.
constexpr double kFailedObjective = 1e3;

/// The group of a monomial: 0 p1, 1 p2, 2 q1, 3 q2, −1 not tuned.
int rollGroup(const fit::Monomial& m) {
  if (m.phi == 0 || m.phi > 2 || m.r > 1) return -1;
  return 2 * m.r + (m.phi - 1);
}

/// J over the cases [first, last) of an evaluation: the mean weighted error plus the weighted
/// mean oscillation excess.
double objectiveOver(const Evaluation& e, std::size_t first, std::size_t last,
                     const TuningOptions& options) {
  double error = 0.0, oscillation = 0.0;
  for (std::size_t k = first; k < last; ++k) {
    error += e.cases[k].weighted;
    oscillation += e.cases[k].oscillation;
  }
  const auto count = static_cast<double>(last - first);
  return error / count + options.oscillation_weight * oscillation / count;
}

/// The cases [first, last) of an evaluation as an evaluation of their own.
Evaluation part(const Evaluation& e, std::size_t first, std::size_t last,
                const TuningOptions& options) {
  Evaluation out;
  out.cases.assign(e.cases.begin() + static_cast<long>(first),
                   e.cases.begin() + static_cast<long>(last));
  out.failures.assign(e.failures.begin() + static_cast<long>(first),
                      e.failures.begin() + static_cast<long>(last));
  for (std::size_t k = 0; k < out.failures.size(); ++k)
    if (!out.failures[k].empty()) {
      out.failed = true;
      out.failure += (out.failure.empty() ? "" : "\n") + out.failures[k];
    }
  out.objective = out.failed || last == first ? (out.failed ? kFailedObjective : 0.0)
                                              : objectiveOver(out, 0, out.cases.size(), options);
  return out;
}

/// Each guarded error less its untuned value, per (maneuver, channel): the constraints g ≤ 0.
/// A failed run violates them all.
std::vector<double> constraintValues(const Evaluation& e, const std::vector<double>& untuned) {
  std::vector<double> g;
  for (std::size_t k = 0; k < e.cases.size(); ++k)
    for (std::size_t c : kGuardedChannels)
      g.push_back(e.failures[k].empty() ? e.cases[k].rms_over_peak[c] - untuned[g.size()] : 1.0);
  return g;
}

/// Slack below which a constraint counts as met (RMS over peak: 1e-9 of a fraction).
constexpr double kConstraintTolerance = 1e-9;

struct ObjectiveData {
  ObjectiveData(const VehicleSpec& spec_in, const SteeringSet& eq20_in,
                const ReferenceRuns& runs_in, std::size_t training_count_in,
                const TuningOptions& options_in, std::vector<double> untuned_errors_in)
      : spec(spec_in),
        eq20(eq20_in),
        runs(runs_in),
        training_count(training_count_in),
        options(options_in),
        untuned_errors(std::move(untuned_errors_in)) {}
  const VehicleSpec& spec;
  const SteeringSet& eq20;
  const ReferenceRuns& runs;  // the training maneuvers, then the held-out ones
  std::size_t training_count;
  const TuningOptions& options;
  std::vector<double> untuned_errors;  // the constraints' bounds, constraintValues' order
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  int evaluations = 0, failed = 0;
  nlopt::opt* opt = nullptr;
  std::string error;  // an exception inside the objective, which NLopt's wrapper would hide
  double penalty = kFailedObjective;  // what a failed run scores: worse than the start
  double anti_roll_bar = 0.0;         // N·m/rad that front_arb.scale multiplies
  // NLopt asks for the objective and the constraints at the same point: evaluated once.
  std::vector<double> last_x;
  Evaluation last;
  // The best point that meets the constraints, and its evaluation: the result.
  std::vector<double> best_feasible_x;
  Evaluation best_feasible;
  double best_feasible_objective = std::numeric_limits<double>::infinity();

  const Evaluation& at(const std::vector<double>& x) {
    if (x == last_x) return last;
    last = evaluateModel4(spec, tunedSet(eq20, x, options, anti_roll_bar), runs, options);
    last.objective = last.failed ? penalty : objectiveOver(last, 0, training_count, options);
    last_x = x;
    ++evaluations;
    failed += last.failed ? 1 : 0;
    const std::vector<double> g = constraintValues(last, untuned_errors);
    const bool feasible =
        std::all_of(g.begin(), g.end(), [](double v) { return v <= kConstraintTolerance; });
    if (feasible && !last.failed && last.objective < best_feasible_objective) {
      best_feasible_objective = last.objective;
      best_feasible_x = x;
      best_feasible = last;
    }
    if (options.progress)
      options.progress(
          evaluations, best_feasible_objective,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return last;
  }
  /// Runs `f` on the evaluation at x; an exception stops NLopt, and is rethrown after it.
  template <typename F>
  void guarded(const double* x, unsigned n, F&& f) {
    try {
      f(at(std::vector<double>(x, x + n)));
    } catch (const std::exception& failure) {
      error = failure.what();
      opt->force_stop();
    }
  }
};

double objective(unsigned n, const double* x, double* gradient, void* data) {
  if (gradient)
    throw std::logic_error("the tuning objective has no gradient: use a derivative-free algorithm");
  auto& d = *static_cast<ObjectiveData*>(data);
  double value = kFailedObjective;
  d.guarded(x, n, [&](const Evaluation& e) { value = e.objective; });
  return value;
}

void constraints(unsigned m, double* result, unsigned n, const double* x, double* gradient,
                 void* data) {
  if (gradient)
    throw std::logic_error(
        "the tuning constraints have no gradient: use a derivative-free "
        "algorithm");
  auto& d = *static_cast<ObjectiveData*>(data);
  std::fill(result, result + m, 1.0);
  d.guarded(x, n, [&](const Evaluation& e) {
    const std::vector<double> g = constraintValues(e, d.untuned_errors);
    std::copy(g.begin(), g.end(), result);
  });
}

nlopt::algorithm nloptAlgorithm(TuningAlgorithm algorithm) {
  switch (algorithm) {
    case TuningAlgorithm::Cobyla:
      return nlopt::LN_COBYLA;
    case TuningAlgorithm::Bobyqa:
      return nlopt::LN_BOBYQA;
    case TuningAlgorithm::DirectL:
      return nlopt::GN_DIRECT_L;
    case TuningAlgorithm::Crs2:
      return nlopt::GN_CRS2_LM;
  }
  return nlopt::LN_COBYLA;
}

/// Each parameter's range: the scale factors', then C_r's.
struct Bounds {
  std::vector<double> lower, upper;
};

Bounds boundsOf(const TuningOptions& options) {
  Bounds b{std::vector<double>(kParameters, options.scale_min),
           std::vector<double>(kParameters, options.scale_max)};
  if (options.tune_cr) {
    b.lower.push_back(options.cr_min);
    b.upper.push_back(options.cr_max);
  }
  if (options.tune_front_anti_roll_bar) {
    b.lower.push_back(0.0);
    b.upper.push_back(options.anti_roll_bar_scale_max);
  }
  return b;
}

/// NLopt's stopping rules and, for the local methods, the first step: a quarter of each
/// parameter's range.
void setStopping(nlopt::opt& opt, const TuningOptions& options, const Bounds& bounds) {
  opt.set_xtol_abs(1e-3);
  opt.set_ftol_rel(1e-6);
  if (options.algorithm != TuningAlgorithm::Cobyla && options.algorithm != TuningAlgorithm::Bobyqa)
    return;
  std::vector<double> step(bounds.lower.size());
  for (std::size_t k = 0; k < step.size(); ++k)
    step[k] = 0.25 * (bounds.upper[k] - bounds.lower[k]);
  // C_r's first step 1 rad/m, a tenth of a car's steer gain, not a quarter of its range.
  if (options.tune_cr) step[kParameters] = 1.0;
  opt.set_initial_step(step);
}

std::string terminationText(nlopt::result r) {
  return r == nlopt::MAXEVAL_REACHED ? "evaluation budget reached"
         : r == nlopt::XTOL_REACHED  ? "parameters converged"
         : r == nlopt::FTOL_REACHED
             ? "objective converged"
             : "stopped (NLopt result " + std::to_string(static_cast<int>(r)) + ")";
}

}  // namespace

const char* tuningAlgorithmName(TuningAlgorithm algorithm) {
  return enumName(kTuningAlgorithmNames, algorithm).data();
}

std::vector<std::string> tuningParameterNames(bool with_cr, bool with_anti_roll_bar) {
  std::vector<std::string> names;
  for (const char* target : {"delta", "gamma"})
    for (const char* group : {"p1", "p2", "q1", "q2"})
      names.push_back(std::string(target) + "." + group);
  if (with_cr) names.emplace_back("delta.cr");
  if (with_anti_roll_bar) names.emplace_back("front_arb.scale");
  return names;
}

SteeringSet tunedSet(const SteeringSet& eq20, const std::vector<double>& x,
                     const TuningOptions& options, double anti_roll_bar) {
  const std::size_t steering = kParameters + (options.tune_cr ? 1 : 0);
  SteeringSet set = scaledRollTerms(
      eq20, std::vector<double>(x.begin(), x.begin() + static_cast<long>(steering)));
  if (!options.tune_front_anti_roll_bar) return set;
  for (auto& wheel : set) {
    auto w = std::make_shared<dynamics::WheelSteeringFunctions>(*wheel);
    w->front_anti_roll_bar_stiffness = x[steering] * anti_roll_bar;
    wheel = w;
  }
  return set;
}

SteeringSet scaledRollTerms(const SteeringSet& eq20, const std::vector<double>& scales) {
  if (scales.size() != kParameters && scales.size() != kParameters + 1)
    throw std::invalid_argument("tuning takes eight scale factors, and C_r");
  for (const auto& wheel : eq20)
    if (wheel->delta.form() != fit::Form::Eq20 || wheel->gamma.form() != fit::Form::Eq20)
      throw std::invalid_argument(
          "tuning scales the roll terms of eq. 20; these files are not all eq20");
  const SteeringSet scaled =
      editedSet(eq20, [&](fit::Target target, const fit::Monomial& m, double value) {
        const int group = rollGroup(m);
        return group < 0 ? value
                         : value * scales[static_cast<std::size_t>(
                                       (target == fit::Target::Delta ? 0 : 4) + group)];
      });
  if (scales.size() == kParameters) return scaled;
  // C_r's constant term; a speed dependence the set already has is kept.
  std::array<double, 4> c = eq20[0]->delta.correction().c;
  c[0] = scales[kParameters];
  return withCorrection(scaled, c);
}

void checkWholeSteps(const std::vector<dynamics::Maneuver>& maneuvers, double dt) {
  for (const dynamics::Maneuver& m : maneuvers) {
    const double steps = m.duration / dt;
    if (std::abs(steps - std::round(steps)) > 1e-6 * steps)
      throw std::invalid_argument(
          "maneuver " + m.source + " lasts " + fmt::format("{:g}", m.duration) +
          " s, not a whole number of " + fmt::format("{:g}", dt) +
          " s steps: choose a step that divides it (the error measures need uniform samples)");
  }
}

ReferenceRuns referenceRuns(const VehicleSpec& spec,
                            const std::vector<dynamics::Maneuver>& maneuvers,
                            const dynamics::SimulationOptions& options) {
  checkWholeSteps(maneuvers, options.dt);
  ReferenceRuns r;
  r.maneuvers = maneuvers;
  r.model1 = parallelMap(r.maneuvers.size(), [&](std::size_t k) {
    return dynamics::simulate(spec, dynamics::VehicleModelKind::Model1, r.maneuvers[k], options);
  });
  return r;
}

Evaluation evaluateModel4(const VehicleSpec& spec, const SteeringSet& set,
                          const ReferenceRuns& references, const TuningOptions& options) {
  Evaluation e;
  // Every run has finished when runTasks returns; each failure stays in its own future.
  auto runs = runTasks(references.maneuvers.size(), [&](std::size_t k) {
    const dynamics::SimulationResult run =
        dynamics::simulate(spec, dynamics::VehicleModelKind::Model4, references.maneuvers[k],
                           options.simulation, copied(set));
    return responseError(run, references.model1[k], options.weights, options.oscillation_cutoff_hz);
  });
  for (std::size_t k = 0; k < runs.size(); ++k) {
    try {
      e.cases.push_back(runs[k].get());
      e.failures.emplace_back();
    } catch (const dynamics::SimulationError& failure) {
      e.failed = true;
      e.failures.push_back(failure.what());
      e.failure +=
          (e.failure.empty() ? "" : "\n") + references.maneuvers[k].name + ": " + failure.what();
      e.cases.push_back({});
    }
  }
  e.objective = e.failed ? kFailedObjective : objectiveOver(e, 0, e.cases.size(), options);
  return e;
}

namespace {

/// Both sets of maneuvers as one: each evaluation runs them all in parallel.
ReferenceRuns joined(const ReferenceRuns& a, const ReferenceRuns& b) {
  ReferenceRuns r = a;
  r.maneuvers.insert(r.maneuvers.end(), b.maneuvers.begin(), b.maneuvers.end());
  r.model1.insert(r.model1.end(), b.model1.begin(), b.model1.end());
  return r;
}

/// What holds the result: the parameters on a bound, and the constraints at their bound.
void recordLimits(TuningResult& result, const Evaluation& at_result,
                  const std::vector<double>& untuned_errors, const ReferenceRuns& runs,
                  const TuningOptions& options) {
  const Bounds bounds = boundsOf(options);
  for (std::size_t k = 0; k < result.after.size(); ++k) {
    const double span = bounds.upper[k] - bounds.lower[k];
    if (result.after[k] - bounds.lower[k] <= 1e-3 * span ||
        bounds.upper[k] - result.after[k] <= 1e-3 * span)
      result.on_bounds.push_back(result.parameter_names[k]);
  }
  if (result.after == result.before) return;
  const std::vector<double> g = constraintValues(at_result, untuned_errors);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const std::size_t k = i / kGuardedChannels.size(),
                      c = kGuardedChannels[i % kGuardedChannels.size()];
    // Active: within 1 % of its bound (relative to the untuned error).
    if (g[i] >= -0.01 * untuned_errors[i])
      result.active_constraints.push_back(
          fmt::format("{} on {}: {:.2f} % RMS of peak, the untuned error", kTunedChannels[c],
                      runs.maneuvers[k].name, 100.0 * untuned_errors[i]));
  }
}

}  // namespace

TuningResult tuneModel4(const VehicleSpec& spec, const SteeringSet& eq20,
                        const ReferenceRuns& training, const TuningOptions& options,
                        const ReferenceRuns& holdout) {
  if (training.maneuvers.empty()) throw std::invalid_argument("the training set is empty");
  if (!(options.scale_min < 1.0 && options.scale_max > 1.0))
    throw std::invalid_argument("the scale bounds must contain 1 (the untuned functions)");
  const double cr_start = eq20[0]->delta.correction().c[0];
  if (options.tune_cr && !(options.cr_min <= cr_start && options.cr_max >= cr_start &&
                           options.cr_min < options.cr_max))
    throw std::invalid_argument(
        fmt::format("the C_r bounds [{:g}, {:g}] rad/m must contain the set's own C_r, {:g} rad/m",
                    options.cr_min, options.cr_max, cr_start));
  const int n =
      kParameters + (options.tune_cr ? 1 : 0) + (options.tune_front_anti_roll_bar ? 1 : 0);
  const double anti_roll_bar =
      eq20[0]->front_anti_roll_bar_stiffness.value_or(spec.front.anti_roll_bar.stiffness);
  if (options.tune_front_anti_roll_bar &&
      !(anti_roll_bar > 0.0 && options.anti_roll_bar_scale_max > 1.0))
    throw std::invalid_argument(fmt::format(
        "tuning the front anti-roll bar scales its stiffness, {:g} N·m/rad, within [0, {:g}]: "
        "it needs a bar and a range that contains 1",
        anti_roll_bar, options.anti_roll_bar_scale_max));
  if (options.algorithm == TuningAlgorithm::Bobyqa && options.max_evaluations < 2 * n + 1)
    throw std::invalid_argument("BOBYQA needs at least 2n + 1 = " + std::to_string(2 * n + 1) +
                                " evaluations for " + std::to_string(n) +
                                " parameters; the budget is " +
                                std::to_string(options.max_evaluations));
  const ReferenceRuns runs = joined(training, holdout);
  const std::size_t n_train = training.maneuvers.size(), n_all = runs.maneuvers.size();
  TuningResult result;
  result.parameter_names = tuningParameterNames(options.tune_cr, options.tune_front_anti_roll_bar);
  result.before.assign(kParameters, 1.0);
  // C_r starts where the set has it (0 for a set never tuned with it).
  if (options.tune_cr) result.before.push_back(eq20[0]->delta.correction().c[0]);
  if (options.tune_front_anti_roll_bar) result.before.push_back(1.0);
  const Bounds bounds = boundsOf(options);
  const Evaluation untuned =
      evaluateModel4(spec, tunedSet(eq20, result.before, options, anti_roll_bar), runs, options);
  if (untuned.failed)
    throw dynamics::SimulationError("the untuned Model 4 fails: " + untuned.failure);
  // The guarded errors themselves: constraintValues against zero bounds.
  const std::vector<double> untuned_errors =
      constraintValues(untuned, std::vector<double>(kGuardedChannels.size() * n_all, 0.0));

  nlopt::srand(options.seed);
  // COBYLA takes the constraints itself; the others under the augmented Lagrangian.
  const bool direct = options.algorithm == TuningAlgorithm::Cobyla;
  const auto size = static_cast<unsigned>(n);
  nlopt::opt opt(direct ? nlopt::LN_COBYLA : nlopt::AUGLAG, size);
  nlopt::opt inner(nloptAlgorithm(options.algorithm), size);
  opt.set_lower_bounds(bounds.lower);
  opt.set_upper_bounds(bounds.upper);
  opt.set_maxeval(options.max_evaluations);
  setStopping(opt, options, bounds);
  if (!direct) {
    setStopping(inner, options, bounds);
    opt.set_local_optimizer(inner);
  }
  ObjectiveData data(spec, eq20, runs, n_train, options, untuned_errors);
  data.opt = &opt;
  data.penalty = 10.0 * objectiveOver(untuned, 0, n_train, options);
  data.anti_roll_bar = anti_roll_bar;
  // The untuned set meets the constraints (with equality): the result is never worse.
  data.best_feasible_x = result.before;
  data.best_feasible = untuned;
  data.best_feasible_objective = objectiveOver(untuned, 0, n_train, options);
  opt.set_min_objective(objective, &data);
  opt.add_inequality_mconstraint(constraints, &data,
                                 std::vector<double>(untuned_errors.size(), kConstraintTolerance));
  std::vector<double> x = result.before;
  double best = 0.0;
  try {
    result.termination = terminationText(opt.optimize(x, best));
  } catch (const nlopt::roundoff_limited&) {
    result.termination = "round-off limited (the best point is kept)";
  } catch (const nlopt::forced_stop&) {
    result.termination = "stopped";
  }
  if (!data.error.empty()) throw std::runtime_error("tuning stopped: " + data.error);
  result.evaluations = data.evaluations;
  result.failed_evaluations = data.failed;
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - data.start).count();
  // The best point that met the constraints; the untuned set when none beat it.
  const bool improved = data.best_feasible_x != result.before;
  result.after = data.best_feasible_x;
  const Evaluation& at_result = data.best_feasible;
  if (!improved) result.termination += "; no improvement on the untuned functions, which are kept";
  result.functions = tunedSet(eq20, result.after, options, anti_roll_bar);
  result.untuned = part(untuned, 0, n_train, options);
  result.tuned = part(at_result, 0, n_train, options);
  result.holdout_untuned = part(untuned, n_train, n_all, options);
  result.holdout_tuned = part(at_result, n_train, n_all, options);
  recordLimits(result, at_result, untuned_errors, runs, options);
  return result;
}

}  // namespace steercal::calibration

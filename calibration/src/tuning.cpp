#include "steercal/calibration/tuning.hpp"

#include <fmt/format.h>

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

struct ObjectiveData {
  const VehicleSpec& spec;
  const SteeringSet& eq20;
  const ReferenceRuns& training;
  const TuningOptions& options;
  std::chrono::steady_clock::time_point start;
  int evaluations = 0, failed = 0;
  double best = std::numeric_limits<double>::infinity();
  nlopt::opt* opt = nullptr;
  std::string error;  // an exception inside the objective, which NLopt's wrapper would hide
  double penalty =
      kFailedObjective;  // what a failed run scores: worse than the start, not absurdly
};

double objective(unsigned n, const double* x, double* gradient, void* data) {
  if (gradient)
    throw std::logic_error("the tuning objective has no gradient: use a derivative-free algorithm");
  auto& d = *static_cast<ObjectiveData*>(data);
  Evaluation e;
  try {
    e = evaluateModel4(d.spec, scaledRollTerms(d.eq20, std::vector<double>(x, x + n)), d.training,
                       d.options);
  } catch (const std::exception& failure) {
    d.error = failure.what();
    d.opt->force_stop();
    return kFailedObjective;
  }
  ++d.evaluations;
  if (e.failed) {
    ++d.failed;
    e.objective = d.penalty;
  }
  d.best = std::min(d.best, e.objective);
  if (d.options.progress)
    d.options.progress(
        d.evaluations, d.best,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - d.start).count());
  return e.objective;
}

}  // namespace

const char* tuningAlgorithmName(TuningAlgorithm algorithm) {
  return enumName(kTuningAlgorithmNames, algorithm).data();
}

std::vector<std::string> tuningParameterNames() {
  std::vector<std::string> names;
  for (const char* target : {"delta", "gamma"})
    for (const char* group : {"p1", "p2", "q1", "q2"})
      names.push_back(std::string(target) + "." + group);
  return names;
}

SteeringSet scaledRollTerms(const SteeringSet& eq20, const std::vector<double>& scales) {
  if (scales.size() != kParameters) throw std::invalid_argument("tuning takes eight scale factors");
  for (const auto& wheel : eq20)
    if (wheel->delta.form() != fit::Form::Eq20 || wheel->gamma.form() != fit::Form::Eq20)
      throw std::invalid_argument(
          "tuning scales the roll terms of eq. 20; these files are not all eq20");
  return editedSet(eq20, [&](fit::Target target, const fit::Monomial& m, double value) {
    const int group = rollGroup(m);
    return group < 0 ? value
                     : value * scales[static_cast<std::size_t>(
                                   (target == fit::Target::Delta ? 0 : 4) + group)];
  });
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
  double error = 0.0, oscillation = 0.0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    try {
      e.cases.push_back(runs[k].get());
      e.failures.emplace_back();
      error += e.cases.back().weighted;
      oscillation += e.cases.back().oscillation;
    } catch (const dynamics::SimulationError& failure) {
      e.failed = true;
      e.failures.push_back(failure.what());
      e.failure +=
          (e.failure.empty() ? "" : "\n") + references.maneuvers[k].name + ": " + failure.what();
      e.cases.push_back({});
    }
  }
  const auto count = static_cast<double>(references.maneuvers.size());
  e.objective = e.failed ? kFailedObjective
                         : error / count + options.oscillation_weight * oscillation / count;
  return e;
}

TuningResult tuneModel4(const VehicleSpec& spec, const SteeringSet& eq20,
                        const ReferenceRuns& training, const TuningOptions& options) {
  if (training.maneuvers.empty()) throw std::invalid_argument("the training set is empty");
  if (!(options.scale_min < 1.0 && options.scale_max > 1.0))
    throw std::invalid_argument("the scale bounds must contain 1 (the untuned functions)");
  if (options.max_evaluations < 2 * kParameters + 1)
    throw std::invalid_argument(
        "BOBYQA needs at least 2n + 1 = 17 evaluations for eight parameters; the budget is " +
        std::to_string(options.max_evaluations));
  TuningResult result;
  result.parameter_names = tuningParameterNames();
  result.before.assign(kParameters, 1.0);
  result.untuned = evaluateModel4(spec, scaledRollTerms(eq20, result.before), training, options);
  if (result.untuned.failed)
    throw dynamics::SimulationError("the untuned Model 4 fails: " + result.untuned.failure);

  const nlopt::algorithm algorithm = options.algorithm == TuningAlgorithm::Bobyqa ? nlopt::LN_BOBYQA
                                     : options.algorithm == TuningAlgorithm::DirectL
                                         ? nlopt::GN_DIRECT_L
                                         : nlopt::GN_CRS2_LM;
  nlopt::srand(options.seed);
  nlopt::opt opt(algorithm, kParameters);
  opt.set_lower_bounds(std::vector<double>(kParameters, options.scale_min));
  opt.set_upper_bounds(std::vector<double>(kParameters, options.scale_max));
  opt.set_maxeval(options.max_evaluations);
  opt.set_xtol_abs(1e-3);
  opt.set_ftol_rel(1e-6);
  if (options.algorithm == TuningAlgorithm::Bobyqa)
    opt.set_initial_step(0.25 * (options.scale_max - options.scale_min));
  ObjectiveData data{spec,
                     eq20,
                     training,
                     options,
                     std::chrono::steady_clock::now(),
                     0,
                     0,
                     std::numeric_limits<double>::infinity(),
                     &opt,
                     {},
                     10.0 * result.untuned.objective};
  opt.set_min_objective(objective, &data);
  std::vector<double> x = result.before;
  double best = 0.0;
  try {
    const nlopt::result r = opt.optimize(x, best);
    result.termination = r == nlopt::MAXEVAL_REACHED ? "evaluation budget reached"
                         : r == nlopt::XTOL_REACHED  ? "parameters converged"
                         : r == nlopt::FTOL_REACHED
                             ? "objective converged"
                             : "stopped (NLopt result " + std::to_string(static_cast<int>(r)) + ")";
  } catch (const nlopt::roundoff_limited&) {
    result.termination = "round-off limited (the best point is kept)";
  } catch (const nlopt::forced_stop&) {
    if (!data.error.empty()) throw std::runtime_error("tuning stopped: " + data.error);
    result.termination = "stopped";
  }
  if (!data.error.empty()) throw std::runtime_error("tuning stopped: " + data.error);
  result.evaluations = data.evaluations;
  result.failed_evaluations = data.failed;
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - data.start).count();
  // Never return something worse than the start (a global method's budget can run out).
  result.after = x;
  result.functions = scaledRollTerms(eq20, x);
  result.tuned = evaluateModel4(spec, result.functions, training, options);
  if (result.tuned.failed || result.tuned.objective > result.untuned.objective) {
    result.after = result.before;
    result.functions = scaledRollTerms(eq20, result.before);
    result.tuned = result.untuned;
    result.termination += "; no improvement on the untuned functions, which are kept";
  }
  return result;
}

}  // namespace steercal::calibration

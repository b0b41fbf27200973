// The integrators of integrators.hpp (docs/dynamics.md, paper §6).
#include "steercal/dynamics/mbs/integrators.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace steercal::dynamics {

namespace {

/// q̈_i at a state into `qdd`; a non-finite result stops the run with the time and state.
void evaluate(Embedding<double>& system, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
              double t, const EvaluationInputs& inputs, IntegratorStatistics& stats,
              Eigen::VectorXd& qdd) {
  ++stats.rhs_calls;
  system.accelerations(q, qd, t, qdd, inputs);
  for (Eigen::Index i = 0; i < qdd.size(); ++i)
    if (!std::isfinite(qdd[i]))
      throw std::runtime_error("the simulation diverged at t = " + fmt::format("{:g}", t) +
                               " s: q_i[" + std::to_string(i) + "] = " + fmt::format("{:g}", q[i]) +
                               ", qd_i = " + fmt::format("{:g}", qd[i]));
}

Eigen::VectorXd evaluate(Embedding<double>& system, const Eigen::VectorXd& q,
                         const Eigen::VectorXd& qd, double t, const EvaluationInputs& inputs,
                         IntegratorStatistics& stats) {
  Eigen::VectorXd qdd;
  evaluate(system, q, qd, t, inputs, stats, qdd);
  return qdd;
}

/// ż at the start of a step, into `z_rate` (zero without a rate function).
void auxiliaryRates(const IntegrationState& s, const IntegratorInputs& inputs,
                    Eigen::VectorXd& z_rate) {
  z_rate.setZero(s.z.size());
  if (inputs.z_rate) inputs.z_rate(s, inputs.u, z_rate);
}

void carryOverPartition(Embedding<double>& system, IntegrationState& state,
                        const EvaluationInputs& inputs, IntegratorStatistics& stats) {
  if (!system.repartition(state.t, inputs)) return;
  ++stats.repartitions;
  state.q = system.coordinates()(system.independent());
  state.qd = system.speeds()(system.independent());
}

}  // namespace

void step(Embedding<double>& system, IntegrationState& s, double dt, FixedStepMethod method,
          IntegratorStatistics& stats, StepWorkspace& w, const IntegratorInputs& inputs,
          std::optional<double> t_end) {
  const long newton_before = system.statistics().newton_iterations;
  const double t0 = s.t;
  // The step's end as the caller counts it (k·dt), also for the last stage: a stage at
  // t0 + dt may round past a sample that the step ends on and read the next one's line.
  const double t1 = t_end ? *t_end : t0 + dt;
  auxiliaryRates(s, inputs, w.z_rate);
  // z is held over the step: every stage reads its value at the step's start; x is a
  // stage's own.
  const auto at = [&](const Eigen::VectorXd& x) { return EvaluationInputs{inputs.u, s.z, x}; };
  evaluate(system, s.q, s.qd, s.t, at(s.x), stats, w.a1);
  const long repartitions = stats.repartitions;
  carryOverPartition(system, s, at(s.x), stats);
  if (stats.repartitions != repartitions) evaluate(system, s.q, s.qd, s.t, at(s.x), stats, w.a1);
  w.x1 = system.stateRates();
  switch (method) {
    case FixedStepMethod::ExplicitEuler:
      s.q += dt * s.qd;
      s.qd += dt * w.a1;
      s.x += dt * w.x1;
      break;
    case FixedStepMethod::SemiImplicitEuler:
      s.qd += dt * w.a1;
      s.q += dt * s.qd;
      s.x += dt * w.x1;
      break;
    case FixedStepMethod::RungeKutta4: {
      // Stage k: position q + c·dt·v_(k−1), speed v_k = q̇ + c·dt·a_(k−1), x + c·dt·ẋ_(k−1).
      w.v2 = s.qd + 0.5 * dt * w.a1;
      w.q_stage = s.q + 0.5 * dt * s.qd;
      w.x_stage = s.x + 0.5 * dt * w.x1;
      evaluate(system, w.q_stage, w.v2, s.t + 0.5 * dt, at(w.x_stage), stats, w.a2);
      w.x2 = system.stateRates();
      w.v3 = s.qd + 0.5 * dt * w.a2;
      w.q_stage = s.q + 0.5 * dt * w.v2;
      w.x_stage = s.x + 0.5 * dt * w.x2;
      evaluate(system, w.q_stage, w.v3, s.t + 0.5 * dt, at(w.x_stage), stats, w.a3);
      w.x3 = system.stateRates();
      w.v4 = s.qd + dt * w.a3;
      w.q_stage = s.q + dt * w.v3;
      w.x_stage = s.x + dt * w.x3;
      evaluate(system, w.q_stage, w.v4, t1, at(w.x_stage), stats, w.a4);
      w.x4 = system.stateRates();
      s.q += dt / 6.0 * (s.qd + 2.0 * w.v2 + 2.0 * w.v3 + w.v4);
      s.qd += dt / 6.0 * (w.a1 + 2.0 * w.a2 + 2.0 * w.a3 + w.a4);
      s.x += dt / 6.0 * (w.x1 + 2.0 * w.x2 + 2.0 * w.x3 + w.x4);
      break;
    }
  }
  s.t = t1;
  s.z += (s.t - t0) * w.z_rate;
  ++stats.steps;
  stats.newton_iterations += system.statistics().newton_iterations - newton_before;
}

void integrateAdaptive(Embedding<double>& system, IntegrationState& s, double t_end,
                       const AdaptiveOptions& options, IntegratorStatistics& stats,
                       const std::function<void(const IntegrationState&)>& observer,
                       const IntegratorInputs& inputs) {
  // Butcher tableau of Dormand & Prince (1980).
  static constexpr double c[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
  static constexpr double a[7][6] = {
      {},
      {1.0 / 5},
      {3.0 / 40, 9.0 / 40},
      {44.0 / 45, -56.0 / 15, 32.0 / 9},
      {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
      {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
      {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  static constexpr double b5[7] = {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784,
                                   11.0 / 84,  0};
  static constexpr double b4[7] = {
      5179.0 / 57600, 0, 7571.0 / 16695, 393.0 / 640, -92097.0 / 339200, 187.0 / 2100, 1.0 / 40};
  const long newton_before = system.statistics().newton_iterations;
  const Eigen::Index n = s.q.size();
  const double t0 = s.t;
  Eigen::VectorXd z_rate;
  auxiliaryRates(s, inputs, z_rate);
  const Eigen::VectorXd z_held = s.z;
  double h = options.initial_step;
  Eigen::VectorXd kq[7], kv[7], kx[7];
  // The error of one component of the 5th-order step against the 4th-order one, in tolerances.
  const auto scaledError = [&](const Eigen::VectorXd& before, const Eigen::VectorXd& after,
                               const Eigen::VectorXd& difference) {
    double worst = 0.0;
    for (Eigen::Index i = 0; i < before.size(); ++i)
      worst = std::max(
          worst, std::abs(difference[i]) / (options.absolute_tolerance +
                                            options.relative_tolerance *
                                                std::max(std::abs(before[i]), std::abs(after[i]))));
    return worst;
  };
  while (s.t < t_end) {
    h = std::min(h, t_end - s.t);
    if (h < options.min_step)
      throw std::runtime_error("the adaptive step fell below " +
                               fmt::format("{:g}", options.min_step) +
                               " s at t = " + fmt::format("{:g}", s.t) + " s");
    for (int i = 0; i < 7; ++i) {
      Eigen::VectorXd q = s.q, v = s.qd, x = s.x;
      for (int j = 0; j < i; ++j) {
        q += h * a[i][j] * kq[j];
        v += h * a[i][j] * kv[j];
        x += h * a[i][j] * kx[j];
      }
      kq[i] = v;
      kv[i] = evaluate(system, q, v, s.t + c[i] * h, {inputs.u, z_held, x}, stats);
      kx[i] = system.stateRates();
    }
    Eigen::VectorXd q5 = s.q, v5 = s.qd, x5 = s.x, error_q = Eigen::VectorXd::Zero(n),
                    error_v = Eigen::VectorXd::Zero(n), error_x = Eigen::VectorXd::Zero(s.x.size());
    for (int i = 0; i < 7; ++i) {
      q5 += h * b5[i] * kq[i];
      v5 += h * b5[i] * kv[i];
      x5 += h * b5[i] * kx[i];
      error_q += h * (b5[i] - b4[i]) * kq[i];
      error_v += h * (b5[i] - b4[i]) * kv[i];
      error_x += h * (b5[i] - b4[i]) * kx[i];
    }
    const double error = std::max({scaledError(s.q, q5, error_q), scaledError(s.qd, v5, error_v),
                                   scaledError(s.x, x5, error_x)});
    if (error <= 1.0) {
      s.t += h;
      s.q = q5;
      s.qd = v5;
      s.x = x5;
      ++stats.steps;
      carryOverPartition(system, s, {inputs.u, z_held, s.x}, stats);
      if (observer) observer(s);
    } else {
      ++stats.rejected_steps;
    }
    const double factor = error == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(error, -0.2), 0.2, 5.0);
    h = std::min(options.max_step, h * factor);
  }
  s.z += (s.t - t0) * z_rate;
  stats.newton_iterations += system.statistics().newton_iterations - newton_before;
}

}  // namespace steercal::dynamics

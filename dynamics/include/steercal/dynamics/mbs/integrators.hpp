#pragma once
// Time integration of the embedded equations (docs/dynamics.md): fixed-step explicit Euler,
// semi-implicit (symplectic) Euler and classical RK4, as in paper §6, and an adaptive
// Dormand–Prince 5(4) for reference solutions. The state is (t, q_i, q̇_i, z, x): z are
// auxiliary states (a controller's integral) whose rates ż, like the exogenous inputs u,
// are evaluated once at the start of a step (of a whole adaptive call) and held over it, so
// z advances by Δt·ż: the zero-order hold of a discrete controller. x are the force
// elements' first-order states (a tyre's contact-patch deflection), integrated with q and
// q̇ by the same method at every stage, at the rates ẋ the elements write. Each
// integrator's stage storage is its caller's (StepWorkspace), so nothing is shared between
// runs.

#include <functional>
#include <optional>
#include <utility>

#include "steercal/dynamics/mbs/embedding.hpp"

namespace steercal::dynamics {

struct IntegrationState {
  IntegrationState() = default;
  IntegrationState(double time, Eigen::VectorXd coordinates, Eigen::VectorXd speeds,
                   Eigen::VectorXd auxiliary = {}, Eigen::VectorXd first_order = {})
      : t(time),
        q(std::move(coordinates)),
        qd(std::move(speeds)),
        z(std::move(auxiliary)),
        x(std::move(first_order)) {}
  double t = 0.0;
  Eigen::VectorXd q, qd;  // independent coordinates and speeds
  Eigen::VectorXd z;      // auxiliary states (none unless the caller sizes it)
  Eigen::VectorXd x;      // the force elements' first-order states (none unless sized)
};

/// What a run feeds its integrator besides the state: the exogenous inputs u, and ż as a
/// function of the state and u (none: z stays). Both are held over a step (see above).
struct IntegratorInputs {
  ValueView u;
  std::function<void(const IntegrationState&, ValueView u, Eigen::VectorXd& z_rate)> z_rate;
};

/// Stage storage of the fixed-step methods, the caller's, reused from step to step.
struct StepWorkspace {
  Eigen::VectorXd a1, a2, a3, a4, v2, v3, v4, q_stage, z_rate;
  Eigen::VectorXd x1, x2, x3, x4, x_stage;  // ẋ of each stage, and a stage's x
};

struct IntegratorStatistics {
  long steps = 0;
  long rejected_steps = 0;
  long rhs_calls = 0;
  long newton_iterations = 0;  // from the embedding, over the integration
  long repartitions = 0;
};

enum class FixedStepMethod { ExplicitEuler, SemiImplicitEuler, RungeKutta4 };

/// One fixed step of size dt, landing at t_end (default t + dt; a caller on a grid k·dt
/// passes it, so that the time is not a running sum). Allocates nothing once the workspace
/// has the state's size.
void step(Embedding<double>& system, IntegrationState& s, double dt, FixedStepMethod method,
          IntegratorStatistics& stats, StepWorkspace& w, const IntegratorInputs& inputs = {},
          std::optional<double> t_end = std::nullopt);

struct AdaptiveOptions {
  double relative_tolerance = 1e-10;
  double absolute_tolerance = 1e-12;
  double initial_step = 1e-3;
  double min_step = 1e-12;
  double max_step = 0.1;
};

/// Dormand–Prince 5(4) with error control from t to t_end; `observer` (optional) is called
/// after every accepted step. ż is held over the whole call: z advances once, at its end.
void integrateAdaptive(Embedding<double>& system, IntegrationState& s, double t_end,
                       const AdaptiveOptions& options, IntegratorStatistics& stats,
                       const std::function<void(const IntegrationState&)>& observer = {},
                       const IntegratorInputs& inputs = {});

}  // namespace steercal::dynamics

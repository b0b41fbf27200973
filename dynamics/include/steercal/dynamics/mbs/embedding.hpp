#pragma once
// Embedding (docs/dynamics.md, paper eq. 11–18): the equations of motion reduced to the
// independent coordinates q_i. With q = [q_i; q_d] and B = [B_i B_d]:
//   q_d from Φ(q) = 0 by warm-started Newton (the paper's CALX and JACOBI),
//   q̇_d = B_d⁻¹(g − B_i q̇_i)                                         (CALDX),
//   B_di = [I; −B_d⁻¹B_i], γ_d = [0; B_d⁻¹γ],
//   [A] = B_diᵀ a B_di,  {R} = B_diᵀ(f − b q̇ − a γ_d),  [A] q̈_i = {R}  (CALDDX, Cholesky).
// No constraint drift by construction: every evaluation solves Φ = 0 and B q̇ = g.
// The independent set is named by the model builder. repartition() checks B_d's condition
// number (exact, in the 1-norm) and, when it is poor, re-chooses the set by full-pivoting
// LU of B (Wehage–Haug); the
// integrators call it between steps and carry the state over. A singular B_d inside an
// evaluation is an error, never a silent change of the state's meaning.
//
// Model, Data, State: the multibody Model is constant and may be shared between threads.
// An Embedding holds what is constant after set-up (the Model's reference, the options,
// the force elements, the decoupled coordinates) and one EmbeddingData, everything its
// evaluations write; one Embedding per simulation. The State (t, q_i, q̇_i, z) is the
// caller's (IntegrationState), and the inputs u and z come with each evaluation
// (EvaluationInputs). The kernels (tree pass, Φ, B and γ, Kane's assembly) branch on the
// structure only (joint and constraint types, patterns), never on values of the state;
// Newton, the LU pivoting and repartition() are the driver code around them.

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "steercal/dynamics/mbs/constraints.hpp"
#include "steercal/dynamics/mbs/evaluation_inputs.hpp"
#include "steercal/dynamics/mbs/force_element.hpp"
#include "steercal/dynamics/mbs/kane.hpp"

namespace steercal::dynamics {

struct EmbeddingOptions {
  int max_newton_iterations = 20;
  double position_tolerance = 1e-12;  // max-norm of Φ
  // Re-partition between steps when 1/(‖B‖₁·‖B_d⁻¹‖₁) falls below this: B_d's condition
  // number measured against the whole Jacobian, so a B_d that is tiny next to B_i counts as
  // ill-conditioned even when it is well-conditioned on its own.
  double min_reciprocal_condition = 1e-6;
  // Inside an evaluation, B_d is singular (an error) when its smallest LU pivot is below
  // this fraction of B's largest entry.
  double singular_pivot_ratio = 1e-12;
};

struct EmbeddingStatistics {
  long evaluations = 0;
  long newton_iterations = 0;
  long repartitions = 0;
  double last_position_residual = 0.0;  // max-norm of Φ after the last solve
  double last_velocity_residual = 0.0;  // max-norm of B q̇ − g
};

/// Everything an Embedding's evaluations write: the per-evaluation workspace (sized on the
/// first evaluation, then reused, so the right-hand side allocates nothing), the motion of
/// the last evaluation (the warm start of the next), the Newton predictor, the statistics,
/// and the partition into independent and dependent coordinates. The partition lives here,
/// not in the constant Model: repartition() changes it between steps, and the integrator
/// carries the state over (integrators.hpp).
template <typename T>
struct EmbeddingData {
  // The partition, and what follows from it.
  std::vector<int> independent, dependent;
  std::vector<int> decoupled;  // positions of the decoupled coordinates in `independent`
  std::vector<unsigned char> decoupled_flags;  // per position in `independent` (empty: none)
  std::vector<int> coupled;                    // the other positions
  EmbeddingPattern pattern;
  std::vector<bool> newton_moving;  // per body: in a loop, and moved by q_d
  // The motion of the last evaluation.
  VectorX<T> q, qd;  // full coordinates and speeds
  std::vector<BodyMotion<T>> bodies;
  std::vector<BodyLoad<T>> loads;
  ConstraintValues<T> constraints;
  // Workspace of accelerations().
  Eigen::PartialPivLU<MatrixX<T>> lu;
  Eigen::LLT<MatrixX<T>> llt;
  KaneScratch<T> kane;
  MatrixX<T> bd, bi_g, dep_solution, dep_of_ind, reduced_mass, coupled_mass, inverse, identity,
      bd_inverse;
  VectorX<T> generalized, step_m, step_i, qd_dep, gamma_d, reduced_rhs, coupled_rhs, coupled_qdd,
      dep_time_rate;
  // The Newton predictor's linearization (double only): valid after an evaluation, until
  // the partition changes.
  bool predictor_valid = false;
  double last_time = 0.0;
  double last_rcond = 1.0;  // B_d's reciprocal condition at the last repartition check
  EmbeddingStatistics statistics;
};

template <typename T>
class Embedding {
 public:
  Embedding(const Model& model, std::vector<int> independent, EmbeddingOptions options = {})
      : model_(model), options_(options) {
    const int n = model.coordinateCount();
    data_.bodies.resize(model.bodies().size());
    data_.loads.resize(model.bodies().size());
    if (static_cast<int>(independent.size()) != model.degreesOfFreedom())
      throw std::invalid_argument("the independent set has " + std::to_string(independent.size()) +
                                  " coordinates; the model has " +
                                  std::to_string(model.degreesOfFreedom()) + " degrees of freedom");
    // The bodies that enter Φ: those the constraints' points are on, and their ancestors.
    in_loop_.assign(model.bodies().size(), false);
    for (const Constraint& c : model.constraints())
      if (!c.assemblyOnly())
        for (int body : {c.a.body, c.b.body})
          for (; body != kGround && !in_loop_[static_cast<std::size_t>(body)];
               body = model.bodies()[static_cast<std::size_t>(body)].joint.parent)
            in_loop_[static_cast<std::size_t>(body)] = true;
    setPartition(std::move(independent));
    data_.q = VectorX<T>::Zero(n);
    data_.qd = VectorX<T>::Zero(n);
  }

  /// Applied forces (springs, dampers, tyres, drives), evaluated in the order added.
  void addForceElement(std::shared_ptr<const ForceElement<T>> element) {
    elements_.push_back(std::move(element));
  }
  const ForceElements<T>& forceElements() const { return elements_; }

  /// The elements' stored energy at the motion of the last evaluation.
  double potentialEnergy(double t, const EvaluationInputs& inputs = {}) const {
    const ForceInput<T> in{model_, data_.bodies, data_.q, data_.qd, t, inputs};
    double energy = 0.0;
    for (const auto& element : elements_) energy += element->potentialEnergy(in);
    return energy;
  }

  /// Marks independent coordinates whose equations are solved separately (Model 3's wheel
  /// spins, paper §3): their coupling terms in [A] are dropped, so each is a 1×1 equation.
  void setDecoupled(const std::vector<int>& coordinates) {
    decoupled_coordinates_ = coordinates;
    locateDecoupled();
  }
  const std::vector<int>& independent() const { return data_.independent; }
  const std::vector<int>& dependent() const { return data_.dependent; }
  const EmbeddingStatistics& statistics() const { return data_.statistics; }
  const VectorX<T>& coordinates() const { return data_.q; }
  const VectorX<T>& speeds() const { return data_.qd; }
  const std::vector<BodyMotion<T>>& bodies() const { return data_.bodies; }
  const EmbeddingData<T>& data() const { return data_; }
  const Model& model() const { return model_; }

  /// Sets the full coordinates (the warm start for q_d, and q_i itself).
  void setCoordinates(const VectorX<T>& q) {
    data_.q = q;
    data_.predictor_valid = false;
  }

  /// Solves q_d with q_i held, from the current warm start, and updates every body's motion.
  /// Throws std::runtime_error with the residual if Newton fails.
  void solvePositions(double t, const EvaluationInputs& inputs = {}) {
    solveLoopPositions(t, inputs.u);
    for (std::size_t k = 0; k < data_.bodies.size(); ++k)
      if (!in_loop_[k]) updateBodyMotion(model_, k, data_.q, data_.qd, data_.bodies, inputs.u);
  }

  /// q̈_i for independent coordinates and speeds (q_i, q̇_i) at time t and the given inputs,
  /// into `qdd`. Once the workspace has its sizes (after the first call), this allocates
  /// nothing unless a force element does.
  void accelerations(const VectorX<T>& q_independent, const VectorX<T>& qd_independent, double t,
                     VectorX<T>& qdd, const EvaluationInputs& inputs = {}) {
    ++data_.statistics.evaluations;
    const int n = model_.coordinateCount(), m = model_.constraintEquationCount();
    const int ni = static_cast<int>(data_.independent.size());
    if constexpr (std::is_same_v<T, double>) {
      // Predictor for Newton's warm start, from the last evaluation's linearization and
      // its constraint curvature: Δq_d = −B_d⁻¹B_i·Δq_i + B_d⁻¹g·Δt + ½γ_D·Δt², with
      // γ_D = B_d⁻¹γ. The last term is q̈_d's part that −E·Δq_i does not carry, exact to
      // second order for a step along q̇ (each RK4 stage's, and Euler's). Newton then
      // usually needs no step.
      data_.step_i.resize(ni);
      if (m > 0 && data_.predictor_valid) {
        for (int k = 0; k < ni; ++k)
          data_.step_i[k] =
              q_independent[k] - data_.q[data_.independent[static_cast<std::size_t>(k)]];
        data_.step_m.noalias() = data_.dep_of_ind.lazyProduct(data_.step_i);
        const double dt = t - data_.last_time;
        for (std::size_t k = 0; k < data_.dependent.size(); ++k)
          data_.q[data_.dependent[k]] += data_.dep_time_rate[static_cast<Eigen::Index>(k)] * dt -
                                         data_.step_m[static_cast<Eigen::Index>(k)] +
                                         0.5 * data_.gamma_d[data_.dependent[k]] * dt * dt;
      }
    }
    for (std::size_t k = 0; k < data_.independent.size(); ++k) {
      data_.q[data_.independent[k]] = q_independent[static_cast<Eigen::Index>(k)];
      data_.qd[data_.independent[k]] = qd_independent[static_cast<Eigen::Index>(k)];
    }
    solveLoopPositions(t, inputs.u);
    if (m > 0) {
      // B at the solved pose: solvePositions' last evaluation was there. One solve gives
      // E = B_d⁻¹B_i and B_d⁻¹g, then q̇_d = B_d⁻¹g − E·q̇_i.
      // Only E's structurally nonzero columns are solved for; the others are exact zeros.
      factorDependent(t);
      const std::vector<int>& active = data_.pattern.e_active_columns;
      const auto na = static_cast<Eigen::Index>(active.size());
      data_.bi_g.resize(m, na + 1);
      for (Eigen::Index k = 0; k < na; ++k)
        data_.bi_g.col(k) = data_.constraints.B.col(
            data_.independent[static_cast<std::size_t>(active[static_cast<std::size_t>(k)])]);
      data_.bi_g.col(na) = data_.constraints.g;
      solveInto(data_.lu, data_.bi_g, data_.dep_solution);
      data_.dep_of_ind.setZero(m, ni);
      for (Eigen::Index k = 0; k < na; ++k)
        data_.dep_of_ind.col(active[static_cast<std::size_t>(k)]) = data_.dep_solution.col(k);
      data_.dep_time_rate = data_.dep_solution.col(na);
      data_.qd_dep = data_.dep_time_rate;
      data_.qd_dep.noalias() -= data_.dep_of_ind.lazyProduct(qd_independent);
      for (std::size_t k = 0; k < data_.dependent.size(); ++k)
        data_.qd[data_.dependent[k]] = data_.qd_dep[static_cast<Eigen::Index>(k)];
    }
    // With constraints, the loop bodies' poses are those of Newton's last pass and only
    // their velocities are new; the other bodies get their whole motion once, here.
    // Without constraints, nothing has been computed yet.
    if (m > 0) {
      for (std::size_t k = 0; k < data_.bodies.size(); ++k)
        if (in_loop_[k])
          updateBodyVelocities(model_, k, data_.q, data_.qd, data_.bodies, inputs.u);
        else
          updateBodyMotion(model_, k, data_.q, data_.qd, data_.bodies, inputs.u);
      // Φ, g and γ at the new speeds; B (same pose) stays from solvePositions. γ_D = B_d⁻¹γ.
      evaluateConstraints(model_, data_.bodies, data_.q, t, data_.constraints, false, false);
      data_.step_m = data_.constraints.g;
      data_.step_m.noalias() -= data_.constraints.B.lazyProduct(data_.qd);
      data_.statistics.last_velocity_residual = maxAbs(data_.step_m);
      solveInto(data_.lu, data_.constraints.gamma, data_.qd_dep);
    } else {
      updateBodyMotion(model_, data_.q, data_.qd, data_.bodies, inputs.u);
      data_.dep_of_ind.resize(0, ni);
      data_.qd_dep.resize(0);
    }
    data_.generalized.setZero(n);
    for (auto& load : data_.loads) load = BodyLoad<T>{};
    const ForceInput<T> in{model_, data_.bodies, data_.q, data_.qd, t, inputs};
    ForceOutput<T> out{data_.loads, data_.generalized};
    for (const auto& element : elements_) element->apply(in, out);
    // [A] and {R} body by body on the embedded columns (B_di = [I; −E], γ_d = [0; γ_D]).
    assembleEmbeddedKane(model_, data_.pattern, data_.independent, data_.dependent, data_.bodies,
                         data_.loads, data_.generalized, data_.dep_of_ind, data_.qd_dep,
                         data_.decoupled_flags, data_.reduced_mass, data_.reduced_rhs, data_.kane);
    // γ_d in full order, for fullAccelerations().
    data_.gamma_d.setZero(n);
    for (std::size_t r = 0; r < data_.dependent.size(); ++r)
      data_.gamma_d[data_.dependent[r]] = data_.qd_dep[static_cast<Eigen::Index>(r)];
    if constexpr (std::is_same_v<T, double>) {
      // For the next call's predictor, E and B_d⁻¹g (the constraints' own time rate) stay.
      data_.last_time = t;
      data_.predictor_valid = m > 0;
    }
    solveReduced(qdd);
  }

  VectorX<T> accelerations(const VectorX<T>& q_independent, const VectorX<T>& qd_independent,
                           double t, const EvaluationInputs& inputs = {}) {
    VectorX<T> qdd;
    accelerations(q_independent, qd_independent, t, qdd, inputs);
    return qdd;
  }

  /// Kane's a and f − b q̇ in all n coordinates at the last evaluation's motion and loads.
  /// The embedded equations are assembled without them; these are for inspection and
  /// checks, and allocate.
  MatrixX<T> massMatrix() const { return fullKane().first; }
  VectorX<T> kaneRightHandSide() const { return fullKane().second; }
  /// [A] of the last evaluation, in the independent set's order, with the decoupled
  /// coordinates' coupling terms dropped.
  const MatrixX<T>& reducedMassMatrix() const { return data_.reduced_mass; }
  const ConstraintValues<T>& constraintValues() const { return data_.constraints; }
  /// All of q̈ from the independent accelerations of the last evaluation:
  /// q̈ = B_di·q̈_i + γ_d (paper eq. 14).
  void fullAccelerations(const VectorX<T>& qdd_independent, VectorX<T>& out) const {
    if (model_.constraintEquationCount() == 0) {
      out.setZero(model_.coordinateCount());
      for (std::size_t k = 0; k < data_.independent.size(); ++k)
        out[data_.independent[k]] = qdd_independent[static_cast<Eigen::Index>(k)];
      return;
    }
    // q̈_I = q̈_i and q̈_D = γ_D − E·q̈_i.
    out = data_.gamma_d;
    for (std::size_t k = 0; k < data_.independent.size(); ++k)
      out[data_.independent[k]] = qdd_independent[static_cast<Eigen::Index>(k)];
    for (std::size_t r = 0; r < data_.dependent.size(); ++r)
      out[data_.dependent[r]] -=
          data_.dep_of_ind.row(static_cast<Eigen::Index>(r)).dot(qdd_independent);
  }
  /// {R} of the last evaluation, in the independent set's order: the generalized forces on
  /// the independent coordinates (zero at a static equilibrium, with q̇ = 0).
  const VectorX<T>& reducedRightHandSide() const { return data_.reduced_rhs; }

 private:
  /// Newton for q_d on the bodies of the constraint loops only (the others do not enter Φ).
  void solveLoopPositions(double t, ValueView u) {
    const int m = model_.constraintEquationCount();
    if (m == 0) return;
    for (int iteration = 0;; ++iteration) {
      // After the first pass only q_d changes, so only the bodies it moves are updated.
      updateBodyMotions(iteration == 0 ? in_loop_ : data_.newton_moving, u);
      evaluateConstraints(model_, data_.bodies, data_.q, t, data_.constraints);
      const double residual = maxAbs(data_.constraints.phi);
      data_.statistics.last_position_residual = residual;
      if (residual <= options_.position_tolerance) {
        // With dual numbers, convergence of the values says nothing about the derivative
        // parts: one more Newton step from the converged point sets them exactly,
        // ∂q_d = −B_d⁻¹ ∂Φ (the implicit-function theorem).
        if constexpr (!std::is_same_v<T, double>) {
          factorDependent(t);
          solveInto(data_.lu, data_.constraints.phi, data_.step_m);
          for (std::size_t k = 0; k < data_.dependent.size(); ++k)
            data_.q[data_.dependent[k]] -= data_.step_m[static_cast<Eigen::Index>(k)];
          updateBodyMotions(data_.newton_moving, u);
          evaluateConstraints(model_, data_.bodies, data_.q, t, data_.constraints);
        }
        return;
      }
      if (iteration == options_.max_newton_iterations || !std::isfinite(residual))
        throw std::runtime_error("the constraints could not be solved at t = " + std::to_string(t) +
                                 " s: |Phi| = " + std::to_string(residual) + " after " +
                                 std::to_string(iteration) + " Newton iterations");
      factorDependent(t);
      solveInto(data_.lu, data_.constraints.phi, data_.step_m);
      for (std::size_t k = 0; k < data_.dependent.size(); ++k)
        data_.q[data_.dependent[k]] -= data_.step_m[static_cast<Eigen::Index>(k)];
      ++data_.statistics.newton_iterations;
    }
  }

  /// The motion of the bodies flagged in `which` (per body), in tree order.
  void updateBodyMotions(const std::vector<bool>& which, ValueView u) {
    for (std::size_t k = 0; k < data_.bodies.size(); ++k)
      if (which[k]) updateBodyMotion(model_, k, data_.q, data_.qd, data_.bodies, u);
  }

  static double maxAbs(const VectorX<T>& v) {
    double worst = 0.0;
    for (Eigen::Index i = 0; i < v.size(); ++i) worst = std::max(worst, std::abs(scalarOf(v[i])));
    return worst;
  }
  static double scalarOf(const T& x) { return scalarValue(x); }

  std::pair<MatrixX<T>, VectorX<T>> fullKane() const {
    std::pair<MatrixX<T>, VectorX<T>> a_f;
    KaneScratch<T> scratch;
    assembleKane(model_, data_.bodies, data_.loads, data_.generalized, a_f.first, a_f.second,
                 scratch);
    return a_f;
  }

  /// out = b(rows, columns), copied without Eigen's index views.
  static void gatherBlock(const MatrixX<T>& b, const std::vector<int>& rows,
                          const std::vector<int>& columns, MatrixX<T>& out) {
    out.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(columns.size()));
    for (std::size_t j = 0; j < columns.size(); ++j)
      for (std::size_t i = 0; i < rows.size(); ++i)
        out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = b(rows[i], columns[j]);
  }

  /// out = the given columns of b, copied without Eigen's index views (which copy the
  /// index list, an allocation).
  static void gatherColumns(const MatrixX<T>& b, const std::vector<int>& columns, MatrixX<T>& out) {
    out.resize(b.rows(), static_cast<Eigen::Index>(columns.size()));
    for (std::size_t k = 0; k < columns.size(); ++k)
      out.col(static_cast<Eigen::Index>(k)) = b.col(columns[k]);
  }

  /// [A] q̈_i = {R}. With decoupled coordinates (Model 3, paper §3), [A] has only their
  /// diagonal (the assembly leaves the coupling out): each is a 1×1 equation, and the rest
  /// is one smaller system.
  void solveReduced(VectorX<T>& qdd) {
    if (data_.decoupled.empty()) {
      solveSpd(data_.reduced_mass, data_.reduced_rhs, qdd);
      return;
    }
    const auto nc = static_cast<Eigen::Index>(data_.coupled.size());
    data_.coupled_mass.resize(nc, nc);
    data_.coupled_rhs.resize(nc);
    for (Eigen::Index j = 0; j < nc; ++j) {
      data_.coupled_rhs[j] = data_.reduced_rhs[data_.coupled[static_cast<std::size_t>(j)]];
      for (Eigen::Index i = 0; i < nc; ++i)
        data_.coupled_mass(i, j) = data_.reduced_mass(data_.coupled[static_cast<std::size_t>(i)],
                                                      data_.coupled[static_cast<std::size_t>(j)]);
    }
    solveSpd(data_.coupled_mass, data_.coupled_rhs, data_.coupled_qdd);
    qdd.resize(data_.reduced_rhs.size());
    for (Eigen::Index j = 0; j < nc; ++j)
      qdd[data_.coupled[static_cast<std::size_t>(j)]] = data_.coupled_qdd[j];
    for (int d : data_.decoupled) {
      if (!(scalarOf(data_.reduced_mass(d, d)) > 0.0))
        throw std::runtime_error(
            "the reduced mass matrix is not positive definite (a decoupled coordinate's diagonal)");
      qdd[d] = data_.reduced_rhs[d] / data_.reduced_mass(d, d);
    }
  }

  void solveSpd(const MatrixX<T>& a, const VectorX<T>& b, VectorX<T>& x) {
    data_.llt.compute(a);
    if (data_.llt.info() != Eigen::Success)
      throw std::runtime_error("the reduced mass matrix is not positive definite");
    solveInto(data_.llt, b, x);
  }

  /// out = A⁻¹ rhs with a factored A. Eigen's triangular solvers skip right-hand-side
  /// entries that compare equal to zero, and a Jet compares by its value alone, so a Jet
  /// entry with a zero value but a nonzero derivative would be skipped. For dual numbers
  /// the solve therefore goes through the explicit inverse (the identity's zeros are true
  /// zeros); for double it is the plain allocation-free solve.
  template <typename Decomposition, typename Rhs, typename Out>
  void solveInto(const Decomposition& d, const Rhs& rhs, Out& out) {
    if constexpr (std::is_same_v<T, double>) {
      out.noalias() = d.solve(rhs);
    } else {
      const Eigen::Index n = d.rows();
      data_.inverse = d.solve(MatrixX<T>::Identity(n, n));
      out.noalias() = data_.inverse * rhs;
    }
  }

  /// Positions of the decoupled coordinates in the independent set; each must be in it.
  void locateDecoupled() {
    data_.decoupled.clear();
    for (int q : decoupled_coordinates_) {
      const auto at = std::find(data_.independent.begin(), data_.independent.end(), q);
      if (at == data_.independent.end())
        throw std::invalid_argument("coordinate " + std::to_string(q) +
                                    " is not independent, so it cannot be decoupled");
      data_.decoupled.push_back(static_cast<int>(at - data_.independent.begin()));
    }
    data_.decoupled_flags.assign(data_.independent.size(), 0);
    for (int d : data_.decoupled) data_.decoupled_flags[static_cast<std::size_t>(d)] = 1;
    data_.coupled.clear();
    for (std::size_t k = 0; k < data_.independent.size(); ++k)
      if (!data_.decoupled_flags[k]) data_.coupled.push_back(static_cast<int>(k));
  }

  void setPartition(std::vector<int> independent) {
    const int n = model_.coordinateCount();
    std::vector<bool> is_independent(static_cast<std::size_t>(n), false);
    for (int i : independent) {
      if (i < 0 || i >= n || is_independent[static_cast<std::size_t>(i)])
        throw std::invalid_argument("independent coordinate " + std::to_string(i) +
                                    " is out of range or repeated");
      is_independent[static_cast<std::size_t>(i)] = true;
    }
    data_.independent = std::move(independent);
    data_.predictor_valid = false;
    data_.dependent.clear();
    for (int i = 0; i < n; ++i)
      if (!is_independent[static_cast<std::size_t>(i)]) data_.dependent.push_back(i);
    data_.pattern = embeddingPattern(model_, data_.independent, data_.dependent);
    // The loop bodies that Newton moves: those with a dependent coordinate in their support.
    data_.newton_moving.assign(model_.bodies().size(), false);
    for (std::size_t k = 0; k < model_.bodies().size(); ++k)
      for (int c : model_.bodies()[k].support)
        if (in_loop_[k] && !is_independent[static_cast<std::size_t>(c)])
          data_.newton_moving[k] = true;
  }

  /// A cheap, allocation-free conditioning measure of the factored B_d: its smallest LU
  /// pivot against the largest entry of B, on the real parts (any scalar type).
  double pivotRatio() const {
    const auto& lu = data_.lu.matrixLU();
    double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
    for (Eigen::Index i = 0; i < lu.rows(); ++i)
      smallest = std::min(smallest, std::abs(scalarOf(lu(i, i))));
    for (Eigen::Index j = 0; j < data_.constraints.B.cols(); ++j)
      for (Eigen::Index i = 0; i < data_.constraints.B.rows(); ++i)
        largest = std::max(largest, std::abs(scalarOf(data_.constraints.B(i, j))));
    return largest > 0.0 ? smallest / largest : 0.0;
  }

  void factorDependent(double t) {
    gatherColumns(data_.constraints.B, data_.dependent, data_.bd);
    data_.lu.compute(data_.bd);
    if (!(pivotRatio() >= options_.singular_pivot_ratio))
      throw std::runtime_error(
          "B_d is singular at t = " + std::to_string(t) +
          " s: the constraints are redundant, or the mechanism is at a dead point for this "
          "choice of independent coordinates");
  }

  /// 1/(‖B‖₁·‖B_d⁻¹‖₁) of the factored B_d, on the real parts, exactly (B_d is small, and
  /// this runs once per step, not per evaluation). Allocation-free once sized.
  double reciprocalCondition() {
    const Eigen::Index m = data_.lu.rows();
    data_.identity.setIdentity(m, m);
    solveInto(data_.lu, data_.identity,
              data_.bd_inverse);  // not data_.inverse: solveInto uses it for Jets
    auto oneNorm = [](const MatrixX<T>& a) {
      double worst = 0.0;
      for (Eigen::Index j = 0; j < a.cols(); ++j) {
        double column = 0.0;
        for (Eigen::Index i = 0; i < a.rows(); ++i) column += std::abs(scalarOf(a(i, j)));
        worst = std::max(worst, column);
      }
      return worst;
    };
    const double product = oneNorm(data_.constraints.B) * oneNorm(data_.bd_inverse);
    return product > 0.0 && std::isfinite(product) ? 1.0 / product : 0.0;
  }

 public:
  /// B_d's reciprocal condition (see EmbeddingOptions) at the last evaluation's pose.
  double lastReciprocalCondition() const { return data_.last_rcond; }

  /// Between steps, at the coordinates of the last evaluation: if B_d's reciprocal
  /// condition is below the option's threshold, re-choose the independent set as the
  /// non-pivot columns of a full-pivoting LU of B. Returns true when the set changed (the
  /// caller re-reads its state).
  bool repartition(double t, const EvaluationInputs& inputs = {}) {
    if (model_.constraintEquationCount() == 0) return false;
    if (data_.statistics.evaluations == 0) {  // nothing factored yet
      updateBodyMotion(model_, data_.q, data_.qd, data_.bodies, inputs.u);
      evaluateConstraints(model_, data_.bodies, data_.q, t, data_.constraints);
      factorDependent(t);
    }
    // B and the factored B_d are those of the last evaluation, at data_.q.
    data_.last_rcond = reciprocalCondition();
    if (data_.last_rcond >= options_.min_reciprocal_condition) return false;
    const Eigen::MatrixXd values =
        data_.constraints.B.unaryExpr([](const T& x) { return scalarOf(x); });
    const Eigen::FullPivLU<Eigen::MatrixXd> full(values);
    const auto& columns = full.permutationQ().indices();
    std::vector<int> independent;
    for (Eigen::Index k = model_.constraintEquationCount(); k < columns.size(); ++k)
      independent.push_back(columns[k]);
    std::sort(independent.begin(), independent.end());
    std::vector<int> current = data_.independent;
    std::sort(current.begin(), current.end());
    if (independent == current) return false;
    for (int q : decoupled_coordinates_)
      if (std::find(independent.begin(), independent.end(), q) == independent.end())
        throw std::runtime_error("B_d is ill-conditioned at t = " + std::to_string(t) +
                                 " s, and the better partition "
                                 "would make the decoupled coordinate " +
                                 std::to_string(q) + " dependent");
    setPartition(std::move(independent));
    locateDecoupled();
    ++data_.statistics.repartitions;
    return true;
  }

 private:
  // Constant after set-up: shared by every evaluation.
  const Model& model_;
  EmbeddingOptions options_;
  std::vector<int> decoupled_coordinates_;  // as given, indices in q
  std::vector<bool> in_loop_;               // per body: enters the constraint equations
  ForceElements<T> elements_;
  EmbeddingData<T> data_;
};

// Instantiated in src/embedding_double.cpp.
extern template class Embedding<double>;

}  // namespace steercal::dynamics

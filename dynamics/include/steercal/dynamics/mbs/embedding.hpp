#pragma once
// Embedding (DESIGN §4, paper eq. 11–18): the equations of motion reduced to the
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
#include "steercal/dynamics/mbs/force_element.hpp"
#include "steercal/dynamics/mbs/kane.hpp"

namespace steercal::dynamics {

struct EmbeddingOptions {
  int max_newton_iterations = 20;
  double position_tolerance = 1e-12;   // max-norm of Φ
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

template <typename T>
class Embedding {
 public:
  Embedding(const Model& model, std::vector<int> independent, EmbeddingOptions options = {})
      : model_(model), options_(options), bodies_(model.bodies().size()), loads_(model.bodies().size()) {
    const int n = model.coordinateCount();
    if (static_cast<int>(independent.size()) != model.degreesOfFreedom())
      throw std::invalid_argument("the independent set has " + std::to_string(independent.size()) +
                                  " coordinates; the model has " + std::to_string(model.degreesOfFreedom()) +
                                  " degrees of freedom");
    // The bodies that enter Φ: those the constraints' points are on, and their ancestors.
    in_loop_.assign(model.bodies().size(), false);
    for (const Constraint& c : model.constraints())
      if (!c.assemblyOnly())
        for (int body : {c.a.body, c.b.body})
          for (; body != kGround && !in_loop_[static_cast<std::size_t>(body)]; body = model.bodies()[static_cast<std::size_t>(body)].joint.parent)
            in_loop_[static_cast<std::size_t>(body)] = true;
    setPartition(std::move(independent));
    q_ = VectorX<T>::Zero(n);
    qd_ = VectorX<T>::Zero(n);
  }

  /// Applied forces (springs, dampers, tyres, drives), evaluated in the order added.
  void addForceElement(std::shared_ptr<const ForceElement<T>> element) { elements_.push_back(std::move(element)); }
  const ForceElements<T>& forceElements() const { return elements_; }

  /// The elements' stored energy at the motion of the last evaluation.
  double potentialEnergy(double t) const {
    const ForceInput<T> in{model_, bodies_, q_, qd_, t};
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
  const std::vector<int>& independent() const { return independent_; }
  const std::vector<int>& dependent() const { return dependent_; }
  const EmbeddingStatistics& statistics() const { return statistics_; }
  const VectorX<T>& coordinates() const { return q_; }
  const VectorX<T>& speeds() const { return qd_; }
  const std::vector<BodyMotion<T>>& bodies() const { return bodies_; }
  const Model& model() const { return model_; }

  /// Sets the full coordinates (the warm start for q_d, and q_i itself).
  void setCoordinates(const VectorX<T>& q) {
    q_ = q;
    predictor_valid_ = false;
  }

  /// Solves q_d with q_i held, from the current warm start, and updates every body's motion.
  /// Throws std::runtime_error with the residual if Newton fails.
  void solvePositions(double t) {
    solveLoopPositions(t);
    for (std::size_t k = 0; k < bodies_.size(); ++k)
      if (!in_loop_[k]) updateBodyMotion(model_, k, q_, qd_, bodies_);
  }

  /// q̈_i for independent coordinates and speeds (q_i, q̇_i) at time t, into `qdd`. Once the
  /// workspace has its sizes (after the first call), this allocates nothing unless a force
  /// element does.
  void accelerations(const VectorX<T>& q_independent, const VectorX<T>& qd_independent, double t, VectorX<T>& qdd) {
    ++statistics_.evaluations;
    const int n = model_.coordinateCount(), m = model_.constraintEquationCount();
    const int ni = static_cast<int>(independent_.size());
    if constexpr (std::is_same_v<T, double>) {
      // Predictor for Newton's warm start, from the last evaluation's linearization and
      // its constraint curvature: Δq_d = −B_d⁻¹B_i·Δq_i + B_d⁻¹g·Δt + ½γ_D·Δt², with
      // γ_D = B_d⁻¹γ. The last term is q̈_d's part that −E·Δq_i does not carry, exact to
      // second order for a step along q̇ (each RK4 stage's, and Euler's). Newton then
      // usually needs no step.
      step_i_.resize(ni);
      if (m > 0 && predictor_valid_) {
        for (int k = 0; k < ni; ++k)
          step_i_[k] = q_independent[k] - q_[independent_[static_cast<std::size_t>(k)]];
        step_m_.noalias() = dep_of_ind_.lazyProduct(step_i_);
        const double dt = t - last_time_;
        for (std::size_t k = 0; k < dependent_.size(); ++k)
          q_[dependent_[k]] += dep_time_rate_[static_cast<Eigen::Index>(k)] * dt - step_m_[static_cast<Eigen::Index>(k)] +
                               0.5 * gamma_d_[dependent_[k]] * dt * dt;
      }
    }
    for (std::size_t k = 0; k < independent_.size(); ++k) {
      q_[independent_[k]] = q_independent[static_cast<Eigen::Index>(k)];
      qd_[independent_[k]] = qd_independent[static_cast<Eigen::Index>(k)];
    }
    solveLoopPositions(t);
    if (m > 0) {
      // B at the solved pose: solvePositions' last evaluation was there. One solve gives
      // E = B_d⁻¹B_i and B_d⁻¹g, then q̇_d = B_d⁻¹g − E·q̇_i.
      // Only E's structurally nonzero columns are solved for; the others are exact zeros.
      factorDependent(t);
      const std::vector<int>& active = pattern_.e_active_columns;
      const auto na = static_cast<Eigen::Index>(active.size());
      bi_g_.resize(m, na + 1);
      for (Eigen::Index k = 0; k < na; ++k) bi_g_.col(k) = constraints_.B.col(independent_[static_cast<std::size_t>(active[static_cast<std::size_t>(k)])]);
      bi_g_.col(na) = constraints_.g;
      solveInto(lu_, bi_g_, dep_solution_);
      dep_of_ind_.setZero(m, ni);
      for (Eigen::Index k = 0; k < na; ++k) dep_of_ind_.col(active[static_cast<std::size_t>(k)]) = dep_solution_.col(k);
      dep_time_rate_ = dep_solution_.col(na);
      qd_dep_ = dep_time_rate_;
      qd_dep_.noalias() -= dep_of_ind_.lazyProduct(qd_independent);
      for (std::size_t k = 0; k < dependent_.size(); ++k) qd_[dependent_[k]] = qd_dep_[static_cast<Eigen::Index>(k)];
    }
    // With constraints, the loop bodies' poses are those of Newton's last pass and only
    // their velocities are new; the other bodies get their whole motion once, here.
    // Without constraints, nothing has been computed yet.
    if (m > 0) {
      for (std::size_t k = 0; k < bodies_.size(); ++k)
        if (in_loop_[k])
          updateBodyVelocities(model_, k, q_, qd_, bodies_);
        else
          updateBodyMotion(model_, k, q_, qd_, bodies_);
      // Φ, g and γ at the new speeds; B (same pose) stays from solvePositions. γ_D = B_d⁻¹γ.
      evaluateConstraints(model_, bodies_, q_, t, constraints_, false, false);
      step_m_ = constraints_.g;
      step_m_.noalias() -= constraints_.B.lazyProduct(qd_);
      statistics_.last_velocity_residual = maxAbs(step_m_);
      solveInto(lu_, constraints_.gamma, qd_dep_);
    } else {
      updateBodyMotion(model_, q_, qd_, bodies_);
      dep_of_ind_.resize(0, ni);
      qd_dep_.resize(0);
    }
    generalized_.setZero(n);
    for (auto& load : loads_) load = BodyLoad<T>{};
    const ForceInput<T> in{model_, bodies_, q_, qd_, t};
    ForceOutput<T> out{loads_, generalized_};
    for (const auto& element : elements_) element->apply(in, out);
    // [A] and {R} body by body on the embedded columns (B_di = [I; −E], γ_d = [0; γ_D]).
    assembleEmbeddedKane(model_, pattern_, independent_, dependent_, bodies_, loads_, generalized_, dep_of_ind_, qd_dep_,
                         decoupled_flags_, reduced_mass_, reduced_rhs_, kane_scratch_);
    // γ_d in full order, for fullAccelerations().
    gamma_d_.setZero(n);
    for (std::size_t r = 0; r < dependent_.size(); ++r) gamma_d_[dependent_[r]] = qd_dep_[static_cast<Eigen::Index>(r)];
    if constexpr (std::is_same_v<T, double>) {
      // For the next call's predictor, E and B_d⁻¹g (the constraints' own time rate) stay.
      last_time_ = t;
      predictor_valid_ = m > 0;
    }
    solveReduced(qdd);
  }

  VectorX<T> accelerations(const VectorX<T>& q_independent, const VectorX<T>& qd_independent, double t) {
    VectorX<T> qdd;
    accelerations(q_independent, qd_independent, t, qdd);
    return qdd;
  }

  /// Kane's a and f − b q̇ in all n coordinates at the last evaluation's motion and loads.
  /// The embedded equations are assembled without them; these are for inspection and
  /// checks, and allocate.
  MatrixX<T> massMatrix() const { return fullKane().first; }
  VectorX<T> kaneRightHandSide() const { return fullKane().second; }
  /// [A] of the last evaluation, in the independent set's order, with the decoupled
  /// coordinates' coupling terms dropped.
  const MatrixX<T>& reducedMassMatrix() const { return reduced_mass_; }
  const ConstraintValues<T>& constraintValues() const { return constraints_; }
  /// All of q̈ from the independent accelerations of the last evaluation:
  /// q̈ = B_di·q̈_i + γ_d (paper eq. 14).
  void fullAccelerations(const VectorX<T>& qdd_independent, VectorX<T>& out) const {
    if (model_.constraintEquationCount() == 0) {
      out.setZero(model_.coordinateCount());
      for (std::size_t k = 0; k < independent_.size(); ++k) out[independent_[k]] = qdd_independent[static_cast<Eigen::Index>(k)];
      return;
    }
    // q̈_I = q̈_i and q̈_D = γ_D − E·q̈_i.
    out = gamma_d_;
    for (std::size_t k = 0; k < independent_.size(); ++k) out[independent_[k]] = qdd_independent[static_cast<Eigen::Index>(k)];
    for (std::size_t r = 0; r < dependent_.size(); ++r)
      out[dependent_[r]] -= dep_of_ind_.row(static_cast<Eigen::Index>(r)).dot(qdd_independent);
  }
  /// {R} of the last evaluation, in the independent set's order: the generalized forces on
  /// the independent coordinates (zero at a static equilibrium, with q̇ = 0).
  const VectorX<T>& reducedRightHandSide() const { return reduced_rhs_; }

 private:
  /// Newton for q_d on the bodies of the constraint loops only (the others do not enter Φ).
  void solveLoopPositions(double t) {
    const int m = model_.constraintEquationCount();
    if (m == 0) return;
    for (int iteration = 0;; ++iteration) {
      // After the first pass only q_d changes, so only the bodies it moves are updated.
      updateBodyMotions(iteration == 0 ? in_loop_ : newton_moving_);
      evaluateConstraints(model_, bodies_, q_, t, constraints_);
      const double residual = maxAbs(constraints_.phi);
      statistics_.last_position_residual = residual;
      if (residual <= options_.position_tolerance) {
        // With dual numbers, convergence of the values says nothing about the derivative
        // parts: one more Newton step from the converged point sets them exactly,
        // ∂q_d = −B_d⁻¹ ∂Φ (the implicit-function theorem).
        if constexpr (!std::is_same_v<T, double>) {
          factorDependent(t);
          solveInto(lu_, constraints_.phi, step_m_);
          for (std::size_t k = 0; k < dependent_.size(); ++k) q_[dependent_[k]] -= step_m_[static_cast<Eigen::Index>(k)];
          updateBodyMotions(newton_moving_);
          evaluateConstraints(model_, bodies_, q_, t, constraints_);
        }
        return;
      }
      if (iteration == options_.max_newton_iterations || !std::isfinite(residual))
        throw std::runtime_error("the constraints could not be solved at t = " + std::to_string(t) +
                                 " s: |Phi| = " + std::to_string(residual) + " after " + std::to_string(iteration) +
                                 " Newton iterations");
      factorDependent(t);
      solveInto(lu_, constraints_.phi, step_m_);
      for (std::size_t k = 0; k < dependent_.size(); ++k) q_[dependent_[k]] -= step_m_[static_cast<Eigen::Index>(k)];
      ++statistics_.newton_iterations;
    }
  }

  /// The motion of the bodies flagged in `which` (per body), in tree order.
  void updateBodyMotions(const std::vector<bool>& which) {
    for (std::size_t k = 0; k < bodies_.size(); ++k)
      if (which[k]) updateBodyMotion(model_, k, q_, qd_, bodies_);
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
    assembleKane(model_, bodies_, loads_, generalized_, a_f.first, a_f.second, scratch);
    return a_f;
  }

  /// out = b(rows, columns), copied without Eigen's index views.
  static void gatherBlock(const MatrixX<T>& b, const std::vector<int>& rows, const std::vector<int>& columns, MatrixX<T>& out) {
    out.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(columns.size()));
    for (std::size_t j = 0; j < columns.size(); ++j)
      for (std::size_t i = 0; i < rows.size(); ++i)
        out(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = b(rows[i], columns[j]);
  }

  /// out = the given columns of b, copied without Eigen's index views (which copy the
  /// index list, an allocation).
  static void gatherColumns(const MatrixX<T>& b, const std::vector<int>& columns, MatrixX<T>& out) {
    out.resize(b.rows(), static_cast<Eigen::Index>(columns.size()));
    for (std::size_t k = 0; k < columns.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = b.col(columns[k]);
  }

  /// [A] q̈_i = {R}. With decoupled coordinates (Model 3, paper §3), [A] has only their
  /// diagonal (the assembly leaves the coupling out): each is a 1×1 equation, and the rest
  /// is one smaller system.
  void solveReduced(VectorX<T>& qdd) {
    if (decoupled_.empty()) {
      solveSpd(reduced_mass_, reduced_rhs_, qdd);
      return;
    }
    const auto nc = static_cast<Eigen::Index>(coupled_.size());
    coupled_mass_.resize(nc, nc);
    coupled_rhs_.resize(nc);
    for (Eigen::Index j = 0; j < nc; ++j) {
      coupled_rhs_[j] = reduced_rhs_[coupled_[static_cast<std::size_t>(j)]];
      for (Eigen::Index i = 0; i < nc; ++i) coupled_mass_(i, j) = reduced_mass_(coupled_[static_cast<std::size_t>(i)], coupled_[static_cast<std::size_t>(j)]);
    }
    solveSpd(coupled_mass_, coupled_rhs_, coupled_qdd_);
    qdd.resize(reduced_rhs_.size());
    for (Eigen::Index j = 0; j < nc; ++j) qdd[coupled_[static_cast<std::size_t>(j)]] = coupled_qdd_[j];
    for (int d : decoupled_) {
      if (!(scalarOf(reduced_mass_(d, d)) > 0.0))
        throw std::runtime_error("the reduced mass matrix is not positive definite (a decoupled coordinate's diagonal)");
      qdd[d] = reduced_rhs_[d] / reduced_mass_(d, d);
    }
  }

  void solveSpd(const MatrixX<T>& a, const VectorX<T>& b, VectorX<T>& x) {
    llt_.compute(a);
    if (llt_.info() != Eigen::Success) throw std::runtime_error("the reduced mass matrix is not positive definite");
    solveInto(llt_, b, x);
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
      inverse_ = d.solve(MatrixX<T>::Identity(n, n));
      out.noalias() = inverse_ * rhs;
    }
  }

  /// Positions of the decoupled coordinates in the independent set; each must be in it.
  void locateDecoupled() {
    decoupled_.clear();
    for (int q : decoupled_coordinates_) {
      const auto at = std::find(independent_.begin(), independent_.end(), q);
      if (at == independent_.end())
        throw std::invalid_argument("coordinate " + std::to_string(q) + " is not independent, so it cannot be decoupled");
      decoupled_.push_back(static_cast<int>(at - independent_.begin()));
    }
    decoupled_flags_.assign(independent_.size(), 0);
    for (int d : decoupled_) decoupled_flags_[static_cast<std::size_t>(d)] = 1;
    coupled_.clear();
    for (std::size_t k = 0; k < independent_.size(); ++k)
      if (!decoupled_flags_[k]) coupled_.push_back(static_cast<int>(k));
  }

  void setPartition(std::vector<int> independent) {
    const int n = model_.coordinateCount();
    std::vector<bool> is_independent(static_cast<std::size_t>(n), false);
    for (int i : independent) {
      if (i < 0 || i >= n || is_independent[static_cast<std::size_t>(i)])
        throw std::invalid_argument("independent coordinate " + std::to_string(i) + " is out of range or repeated");
      is_independent[static_cast<std::size_t>(i)] = true;
    }
    independent_ = std::move(independent);
    predictor_valid_ = false;
    dependent_.clear();
    for (int i = 0; i < n; ++i)
      if (!is_independent[static_cast<std::size_t>(i)]) dependent_.push_back(i);
    pattern_ = embeddingPattern(model_, independent_, dependent_);
    // The loop bodies that Newton moves: those with a dependent coordinate in their support.
    newton_moving_.assign(model_.bodies().size(), false);
    for (std::size_t k = 0; k < model_.bodies().size(); ++k)
      for (int c : model_.bodies()[k].support)
        if (in_loop_[k] && !is_independent[static_cast<std::size_t>(c)]) newton_moving_[k] = true;
  }

  /// A cheap, allocation-free conditioning measure of the factored B_d: its smallest LU
  /// pivot against the largest entry of B, on the real parts (any scalar type).
  double pivotRatio() const {
    const auto& lu = lu_.matrixLU();
    double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
    for (Eigen::Index i = 0; i < lu.rows(); ++i) smallest = std::min(smallest, std::abs(scalarOf(lu(i, i))));
    for (Eigen::Index j = 0; j < constraints_.B.cols(); ++j)
      for (Eigen::Index i = 0; i < constraints_.B.rows(); ++i)
        largest = std::max(largest, std::abs(scalarOf(constraints_.B(i, j))));
    return largest > 0.0 ? smallest / largest : 0.0;
  }

  void factorDependent(double t) {
    gatherColumns(constraints_.B, dependent_, bd_);
    lu_.compute(bd_);
    if (!(pivotRatio() >= options_.singular_pivot_ratio))
      throw std::runtime_error("B_d is singular at t = " + std::to_string(t) +
                               " s: the constraints are redundant, or the mechanism is at a dead point for this "
                               "choice of independent coordinates");
  }

  /// 1/(‖B‖₁·‖B_d⁻¹‖₁) of the factored B_d, on the real parts, exactly (B_d is small, and
  /// this runs once per step, not per evaluation). Allocation-free once sized.
  double reciprocalCondition() {
    const Eigen::Index m = lu_.rows();
    identity_.setIdentity(m, m);
    solveInto(lu_, identity_, bd_inverse_);  // not inverse_: solveInto uses it for Jets
    auto oneNorm = [](const MatrixX<T>& a) {
      double worst = 0.0;
      for (Eigen::Index j = 0; j < a.cols(); ++j) {
        double column = 0.0;
        for (Eigen::Index i = 0; i < a.rows(); ++i) column += std::abs(scalarOf(a(i, j)));
        worst = std::max(worst, column);
      }
      return worst;
    };
    const double product = oneNorm(constraints_.B) * oneNorm(bd_inverse_);
    return product > 0.0 && std::isfinite(product) ? 1.0 / product : 0.0;
  }

 public:
  /// B_d's reciprocal condition (see EmbeddingOptions) at the last evaluation's pose.
  double lastReciprocalCondition() const { return last_rcond_; }

  /// Between steps, at the coordinates of the last evaluation: if B_d's reciprocal
  /// condition is below the option's threshold, re-choose the independent set as the
  /// non-pivot columns of a full-pivoting LU of B. Returns true when the set changed (the
  /// caller re-reads its state).
  bool repartition(double t) {
    if (model_.constraintEquationCount() == 0) return false;
    if (statistics_.evaluations == 0) {  // nothing factored yet
      updateBodyMotion(model_, q_, qd_, bodies_);
      evaluateConstraints(model_, bodies_, q_, t, constraints_);
      factorDependent(t);
    }
    // B and the factored B_d are those of the last evaluation, at q_.
    last_rcond_ = reciprocalCondition();
    if (last_rcond_ >= options_.min_reciprocal_condition) return false;
    const Eigen::MatrixXd values = constraints_.B.unaryExpr([](const T& x) { return scalarOf(x); });
    const Eigen::FullPivLU<Eigen::MatrixXd> full(values);
    const auto& columns = full.permutationQ().indices();
    std::vector<int> independent;
    for (Eigen::Index k = model_.constraintEquationCount(); k < columns.size(); ++k) independent.push_back(columns[k]);
    std::sort(independent.begin(), independent.end());
    std::vector<int> current = independent_;
    std::sort(current.begin(), current.end());
    if (independent == current) return false;
    for (int q : decoupled_coordinates_)
      if (std::find(independent.begin(), independent.end(), q) == independent.end())
        throw std::runtime_error("B_d is ill-conditioned at t = " + std::to_string(t) + " s, and the better partition "
                                 "would make the decoupled coordinate " + std::to_string(q) + " dependent");
    setPartition(std::move(independent));
    locateDecoupled();
    ++statistics_.repartitions;
    return true;
  }

 private:
  const Model& model_;
  EmbeddingOptions options_;
  std::vector<int> independent_, dependent_;
  std::vector<int> decoupled_coordinates_;  // as given, indices in q
  std::vector<int> decoupled_;              // their positions in independent_
  std::vector<unsigned char> decoupled_flags_;  // per position in independent_ (empty: none)
  std::vector<int> coupled_;                // the other positions
  std::vector<BodyMotion<T>> bodies_;
  std::vector<BodyLoad<T>> loads_;
  ConstraintValues<T> constraints_;
  Eigen::PartialPivLU<MatrixX<T>> lu_;
  Eigen::LLT<MatrixX<T>> llt_;
  KaneScratch<T> kane_scratch_;
  // Workspace of accelerations(), sized on the first call.
  MatrixX<T> bd_, bi_g_, dep_solution_, dep_of_ind_, reduced_mass_, coupled_mass_, inverse_, identity_, bd_inverse_;
  VectorX<T> q_, qd_, generalized_, step_m_, step_i_, qd_dep_, gamma_d_, reduced_rhs_, coupled_rhs_, coupled_qdd_, dep_time_rate_;
  EmbeddingPattern pattern_;  // of the current partition
  std::vector<bool> in_loop_;        // per body: enters the constraint equations
  std::vector<bool> newton_moving_;  // per body: in a loop, and moved by q_d
  // The Newton predictor's linearization (double only): valid after an evaluation, until
  // the partition changes.
  bool predictor_valid_ = false;
  double last_time_ = 0.0;
  ForceElements<T> elements_;
  EmbeddingStatistics statistics_;
  double last_rcond_ = 1.0;
};

// Instantiated in src/embedding_double.cpp.
extern template class Embedding<double>;

}  // namespace steercal::dynamics

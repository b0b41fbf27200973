#pragma once
// Embedding (DESIGN §4, paper eq. 11–18): the equations of motion reduced to the
// independent coordinates q_i. With q = [q_i; q_d] and B = [B_i B_d]:
//   q_d from Φ(q) = 0 by warm-started Newton (the paper's CALX and JACOBI),
//   q̇_d = B_d⁻¹(g − B_i q̇_i)                                         (CALDX),
//   B_di = [I; −B_d⁻¹B_i], γ_d = [0; B_d⁻¹γ],
//   [A] = B_diᵀ a B_di,  {R} = B_diᵀ(f − b q̇ − a γ_d),  [A] q̈_i = {R}  (CALDDX, Cholesky).
// No constraint drift by construction: every evaluation solves Φ = 0 and B q̇ = g.
// The independent set is named by the model builder. repartition() checks B_d's condition
// and, when it is poor, re-chooses the set by full-pivoting LU of B (Wehage–Haug); the
// integrators call it between steps and carry the state over. A singular B_d inside an
// evaluation is an error, never a silent change of the state's meaning.

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "steercal/dynamics/mbs/constraints.hpp"
#include "steercal/dynamics/mbs/kane.hpp"

namespace steercal::dynamics {

struct EmbeddingOptions {
  int max_newton_iterations = 20;
  double position_tolerance = 1e-12;   // max-norm of Φ
  double min_reciprocal_condition = 1e-8;  // of B_d, before re-partitioning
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
  /// Applied forces: fills one load per body and the generalized forces (zeroed before).
  using Forces = std::function<void(const std::vector<BodyMotion<T>>& bodies, const VectorX<T>& q,
                                    const VectorX<T>& qd, double t, std::vector<BodyLoad<T>>& loads,
                                    VectorX<T>& generalized)>;

  Embedding(const Model& model, std::vector<int> independent, EmbeddingOptions options = {})
      : model_(model), options_(options), bodies_(model.bodies().size()), loads_(model.bodies().size()) {
    const int n = model.coordinateCount();
    if (static_cast<int>(independent.size()) != model.degreesOfFreedom())
      throw std::invalid_argument("the independent set has " + std::to_string(independent.size()) +
                                  " coordinates; the model has " + std::to_string(model.degreesOfFreedom()) +
                                  " degrees of freedom");
    setPartition(std::move(independent));
    q_ = VectorX<T>::Zero(n);
    qd_ = VectorX<T>::Zero(n);
  }

  void setForces(Forces forces) { forces_ = std::move(forces); }

  /// Marks independent coordinates whose equations are solved separately (Model 3's wheel
  /// spins, paper §3): their coupling terms in [A] are dropped, so each is a 1×1 equation.
  void setDecoupled(const std::vector<int>& coordinates) {
    decoupled_.clear();
    for (int q : coordinates) {
      const auto at = std::find(independent_.begin(), independent_.end(), q);
      if (at == independent_.end())
        throw std::invalid_argument("coordinate " + std::to_string(q) + " is not independent, so it cannot be decoupled");
      decoupled_.push_back(static_cast<int>(at - independent_.begin()));
    }
  }
  const std::vector<int>& independent() const { return independent_; }
  const std::vector<int>& dependent() const { return dependent_; }
  const EmbeddingStatistics& statistics() const { return statistics_; }
  const VectorX<T>& coordinates() const { return q_; }
  const VectorX<T>& speeds() const { return qd_; }
  const std::vector<BodyMotion<T>>& bodies() const { return bodies_; }
  const Model& model() const { return model_; }

  /// Sets the full coordinates (the warm start for q_d, and q_i itself).
  void setCoordinates(const VectorX<T>& q) { q_ = q; }

  /// Solves q_d with q_i held, from the current warm start. Throws std::runtime_error with
  /// the residual if Newton fails.
  void solvePositions(double t) {
    const int m = model_.constraintEquationCount();
    if (m == 0) return;
    for (int iteration = 0;; ++iteration) {
      updateBodyMotion(model_, q_, qd_, bodies_);
      evaluateConstraints(model_, bodies_, q_, t, constraints_);
      const double residual = maxAbs(constraints_.phi);
      statistics_.last_position_residual = residual;
      if (residual <= options_.position_tolerance) return;
      if (iteration == options_.max_newton_iterations || !std::isfinite(residual))
        throw std::runtime_error("the constraints could not be solved at t = " + std::to_string(t) +
                                 " s: |Phi| = " + std::to_string(residual) + " after " + std::to_string(iteration) +
                                 " Newton iterations");
      factorDependent(t);
      const VectorX<T> step = lu_.solve(constraints_.phi);
      for (std::size_t k = 0; k < dependent_.size(); ++k) q_[dependent_[k]] -= step[static_cast<Eigen::Index>(k)];
      ++statistics_.newton_iterations;
    }
  }

  /// q̈_i for independent coordinates and speeds (q_i, q̇_i) at time t.
  VectorX<T> accelerations(const VectorX<T>& q_independent, const VectorX<T>& qd_independent, double t) {
    ++statistics_.evaluations;
    for (std::size_t k = 0; k < independent_.size(); ++k) {
      q_[independent_[k]] = q_independent[static_cast<Eigen::Index>(k)];
      qd_[independent_[k]] = qd_independent[static_cast<Eigen::Index>(k)];
    }
    solvePositions(t);
    const int n = model_.coordinateCount(), m = model_.constraintEquationCount();
    if (m > 0) {
      // B at the solved pose (solvePositions left it evaluated there).
      evaluateConstraints(model_, bodies_, q_, t, constraints_);
      factorDependent(t);
      const MatrixX<T> bi = constraints_.B(Eigen::all, independent_);
      const VectorX<T> qd_dep = lu_.solve(constraints_.g - bi * qd_independent);
      for (std::size_t k = 0; k < dependent_.size(); ++k) qd_[dependent_[k]] = qd_dep[static_cast<Eigen::Index>(k)];
    }
    updateBodyMotion(model_, q_, qd_, bodies_);
    VectorX<T> generalized = VectorX<T>::Zero(n);
    for (auto& load : loads_) load = BodyLoad<T>{};
    if (forces_) forces_(bodies_, q_, qd_, t, loads_, generalized);
    assembleKane(model_, bodies_, loads_, generalized, mass_, rhs_);
    if (m == 0) {
      MatrixX<T> a = mass_;
      decouple(a);
      return solveSpd(a, rhs_);
    }
    evaluateConstraints(model_, bodies_, q_, t, constraints_);
    statistics_.last_velocity_residual = maxAbs(VectorX<T>(constraints_.B * qd_ - constraints_.g));
    // B_di and γ_d in full coordinate order.
    const int ni = static_cast<int>(independent_.size());
    const MatrixX<T> bi = constraints_.B(Eigen::all, independent_);
    const MatrixX<T> dep_of_ind = -lu_.solve(bi);
    const VectorX<T> gamma_dep = lu_.solve(constraints_.gamma);
    MatrixX<T> bdi = MatrixX<T>::Zero(n, ni);
    VectorX<T> gamma_d = VectorX<T>::Zero(n);
    for (int k = 0; k < ni; ++k) bdi(independent_[static_cast<std::size_t>(k)], k) = T(1.0);
    for (std::size_t r = 0; r < dependent_.size(); ++r) {
      bdi.row(dependent_[r]) = dep_of_ind.row(static_cast<Eigen::Index>(r));
      gamma_d[dependent_[r]] = gamma_dep[static_cast<Eigen::Index>(r)];
    }
    MatrixX<T> reduced_mass = bdi.transpose() * mass_ * bdi;
    const VectorX<T> reduced_rhs = bdi.transpose() * (rhs_ - mass_ * gamma_d);
    decouple(reduced_mass);
    return solveSpd(reduced_mass, reduced_rhs);
  }

  /// Full q̇ after the last accelerations() call, and the reduced mass matrix's use.
  const MatrixX<T>& massMatrix() const { return mass_; }
  const VectorX<T>& kaneRightHandSide() const { return rhs_; }
  const ConstraintValues<T>& constraintValues() const { return constraints_; }

 private:
  static double maxAbs(const VectorX<T>& v) {
    double worst = 0.0;
    for (Eigen::Index i = 0; i < v.size(); ++i) worst = std::max(worst, std::abs(scalarOf(v[i])));
    return worst;
  }
  static double scalarOf(double x) { return x; }
  template <typename J>
  static double scalarOf(const J& x) {
    return scalarOf(x.a);
  }

  void decouple(MatrixX<T>& reduced_mass) const {
    for (int d : decoupled_) {
      const T diagonal = reduced_mass(d, d);
      reduced_mass.row(d).setZero();
      reduced_mass.col(d).setZero();
      reduced_mass(d, d) = diagonal;
    }
  }

  static VectorX<T> solveSpd(const MatrixX<T>& a, const VectorX<T>& b) {
    const Eigen::LLT<MatrixX<T>> llt(a);
    if (llt.info() != Eigen::Success) throw std::runtime_error("the reduced mass matrix is not positive definite");
    return llt.solve(b);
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
    dependent_.clear();
    for (int i = 0; i < n; ++i)
      if (!is_independent[static_cast<std::size_t>(i)]) dependent_.push_back(i);
  }

  /// The condition test runs on the real parts, so it works for any scalar type.
  double reciprocalConditionOfDependent() const {
    const MatrixX<T> bd = constraints_.B(Eigen::all, dependent_);
    const Eigen::MatrixXd values = bd.unaryExpr([](const T& x) { return scalarOf(x); });
    return Eigen::PartialPivLU<Eigen::MatrixXd>(values).rcond();
  }

  void factorDependent(double t) {
    lu_.compute(constraints_.B(Eigen::all, dependent_));
    last_rcond_ = reciprocalConditionOfDependent();
    if (!(last_rcond_ >= options_.min_reciprocal_condition * 1e-6))
      throw std::runtime_error("B_d is singular at t = " + std::to_string(t) +
                               " s: the constraints are redundant, or the mechanism is at a dead point for this "
                               "choice of independent coordinates");
  }

 public:
  /// At the coordinates of the last evaluation: if B_d's reciprocal condition is below the option's
  /// threshold, re-choose the independent set as the non-pivot columns of a full-pivoting
  /// LU of B. Returns true when the set changed (the caller re-reads its state).
  bool repartition(double t) {
    if (model_.constraintEquationCount() == 0 || last_rcond_ >= options_.min_reciprocal_condition) return false;
    updateBodyMotion(model_, q_, qd_, bodies_);
    evaluateConstraints(model_, bodies_, q_, t, constraints_);
    if (reciprocalConditionOfDependent() >= options_.min_reciprocal_condition) return false;
    const Eigen::MatrixXd values = constraints_.B.unaryExpr([](const T& x) { return scalarOf(x); });
    const Eigen::FullPivLU<Eigen::MatrixXd> full(values);
    const auto& columns = full.permutationQ().indices();
    std::vector<int> independent;
    for (Eigen::Index k = model_.constraintEquationCount(); k < columns.size(); ++k) independent.push_back(columns[k]);
    std::sort(independent.begin(), independent.end());
    if (independent == independent_) return false;
    setPartition(std::move(independent));
    ++statistics_.repartitions;
    return true;
  }

 private:
  const Model& model_;
  EmbeddingOptions options_;
  std::vector<int> independent_, dependent_;
  std::vector<int> decoupled_;  // positions in independent_
  std::vector<BodyMotion<T>> bodies_;
  std::vector<BodyLoad<T>> loads_;
  ConstraintValues<T> constraints_;
  Eigen::PartialPivLU<MatrixX<T>> lu_;
  MatrixX<T> mass_;
  VectorX<T> q_, qd_, rhs_;
  Forces forces_;
  EmbeddingStatistics statistics_;
  double last_rcond_ = 1.0;
};

}  // namespace steercal::dynamics

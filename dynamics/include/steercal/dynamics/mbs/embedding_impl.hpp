#pragma once
// The definitions of Embedding<T>'s members (embedding.hpp). Only the translation units that
// instantiate an Embedding include this: src/embedding_double.cpp for double, and the
// derivative tests' tests/dynamics/embedding_jet.cpp for ceres::Jet. Every other file sees
// the declarations alone, so it neither parses nor instantiates the multibody kernels.

#include "steercal/dynamics/mbs/embedding.hpp"

namespace steercal::dynamics {

template <typename T>
Embedding<T>::Embedding(const Model& model, std::vector<int> independent, EmbeddingOptions options)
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

template <typename T>
double Embedding<T>::potentialEnergy(double t, const EvaluationInputs& inputs) const {
  const ForceInput<T> in{model_, data_.bodies, data_.q, data_.qd, t, inputs};
  double energy = 0.0;
  for (const auto& element : elements_) energy += element->potentialEnergy(in);
  return energy;
}

template <typename T>
void Embedding<T>::setDecoupled(const std::vector<int>& coordinates) {
  decoupled_coordinates_ = coordinates;
  locateDecoupled();
}

template <typename T>
void Embedding<T>::solvePositions(double t, const EvaluationInputs& inputs) {
  solveLoopPositions(t, inputs.u);
  for (std::size_t k = 0; k < data_.bodies.size(); ++k)
    if (!in_loop_[k]) updateBodyMotion(model_, k, data_.q, data_.qd, data_.bodies, inputs.u);
}

template <typename T>
void Embedding<T>::accelerations(const VectorX<T>& q_independent, const VectorX<T>& qd_independent,
                                 double t, VectorX<T>& qdd, const EvaluationInputs& inputs) {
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

template <typename T>
VectorX<T> Embedding<T>::accelerations(const VectorX<T>& q_independent,
                                       const VectorX<T>& qd_independent, double t,
                                       const EvaluationInputs& inputs) {
  VectorX<T> qdd;
  accelerations(q_independent, qd_independent, t, qdd, inputs);
  return qdd;
}

template <typename T>
void Embedding<T>::fullAccelerations(const VectorX<T>& qdd_independent, VectorX<T>& out) const {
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

template <typename T>
void Embedding<T>::solveLoopPositions(double t, ValueView u) {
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

template <typename T>
void Embedding<T>::updateBodyMotions(const std::vector<bool>& which, ValueView u) {
  for (std::size_t k = 0; k < data_.bodies.size(); ++k)
    if (which[k]) updateBodyMotion(model_, k, data_.q, data_.qd, data_.bodies, u);
}

template <typename T>
double Embedding<T>::maxAbs(const VectorX<T>& v) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) worst = std::max(worst, std::abs(scalarOf(v[i])));
  return worst;
}

template <typename T>
std::pair<MatrixX<T>, VectorX<T>> Embedding<T>::fullKane() const {
  std::pair<MatrixX<T>, VectorX<T>> a_f;
  KaneScratch<T> scratch;
  assembleKane(model_, data_.bodies, data_.loads, data_.generalized, a_f.first, a_f.second,
               scratch);
  return a_f;
}

template <typename T>
void Embedding<T>::gatherColumns(const MatrixX<T>& b, const std::vector<int>& columns,
                                 MatrixX<T>& out) {
  out.resize(b.rows(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t k = 0; k < columns.size(); ++k)
    out.col(static_cast<Eigen::Index>(k)) = b.col(columns[k]);
}

template <typename T>
void Embedding<T>::solveReduced(VectorX<T>& qdd) {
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

template <typename T>
void Embedding<T>::solveSpd(const MatrixX<T>& a, const VectorX<T>& b, VectorX<T>& x) {
  data_.llt.compute(a);
  if (data_.llt.info() != Eigen::Success)
    throw std::runtime_error("the reduced mass matrix is not positive definite");
  solveInto(data_.llt, b, x);
}

template <typename T>
template <typename Decomposition, typename Rhs, typename Out>
void Embedding<T>::solveInto(const Decomposition& d, const Rhs& rhs, Out& out) {
  if constexpr (std::is_same_v<T, double>) {
    out.noalias() = d.solve(rhs);
  } else {
    const Eigen::Index n = d.rows();
    data_.inverse = d.solve(MatrixX<T>::Identity(n, n));
    out.noalias() = data_.inverse * rhs;
  }
}

template <typename T>
void Embedding<T>::locateDecoupled() {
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

template <typename T>
void Embedding<T>::setPartition(std::vector<int> independent) {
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

template <typename T>
double Embedding<T>::pivotRatio() const {
  const auto& lu = data_.lu.matrixLU();
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (Eigen::Index i = 0; i < lu.rows(); ++i)
    smallest = std::min(smallest, std::abs(scalarOf(lu(i, i))));
  for (Eigen::Index j = 0; j < data_.constraints.B.cols(); ++j)
    for (Eigen::Index i = 0; i < data_.constraints.B.rows(); ++i)
      largest = std::max(largest, std::abs(scalarOf(data_.constraints.B(i, j))));
  return largest > 0.0 ? smallest / largest : 0.0;
}

template <typename T>
void Embedding<T>::factorDependent(double t) {
  gatherColumns(data_.constraints.B, data_.dependent, data_.bd);
  data_.lu.compute(data_.bd);
  if (!(pivotRatio() >= options_.singular_pivot_ratio))
    throw std::runtime_error(
        "B_d is singular at t = " + std::to_string(t) +
        " s: the constraints are redundant, or the mechanism is at a dead point for this "
        "choice of independent coordinates");
}

template <typename T>
double Embedding<T>::reciprocalCondition() {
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

template <typename T>
bool Embedding<T>::repartition(double t, const EvaluationInputs& inputs) {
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

}  // namespace steercal::dynamics

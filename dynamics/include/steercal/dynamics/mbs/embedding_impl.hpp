#pragma once
// The definitions of EmbeddingModel<T>'s members (embedding.hpp). Only the translation
// units that instantiate an embedding include this: src/embedding_double.cpp for double,
// and the derivative tests' tests/dynamics/embedding_jet.cpp for ceres::Jet. Every other
// file sees the declarations alone, so it neither parses nor instantiates the kernels.

#include <fmt/format.h>

#include "steercal/dynamics/mbs/embedding.hpp"

namespace steercal::dynamics {

template <typename T>
EmbeddingModel<T>::EmbeddingModel(const Model& model, EmbeddingOptions options)
    : model_(model), options_(options) {
  // The bodies that enter Φ: those the constraints' points are on, and their ancestors.
  in_loop_.assign(model.bodies().size(), false);
  for (const Constraint& c : model.constraints())
    if (!c.assemblyOnly())
      for (int body : {c.a.body, c.b.body})
        for (; body != kGround && !in_loop_[static_cast<std::size_t>(body)];
             body = model.bodies()[static_cast<std::size_t>(body)].joint.parent)
          in_loop_[static_cast<std::size_t>(body)] = true;
}

template <typename T>
EmbeddingData<T> EmbeddingModel<T>::makeData(std::vector<int> independent) const {
  if (static_cast<int>(independent.size()) != model_.degreesOfFreedom())
    throw std::invalid_argument("the independent set has " + std::to_string(independent.size()) +
                                " coordinates; the model has " +
                                std::to_string(model_.degreesOfFreedom()) + " degrees of freedom");
  EmbeddingData<T> data;
  data.bodies.resize(model_.bodies().size());
  data.loads.resize(model_.bodies().size());
  setPartition(data, std::move(independent));
  locateDecoupled(data);
  data.q = VectorX<T>::Zero(model_.coordinateCount());
  data.qd = VectorX<T>::Zero(model_.coordinateCount());
  return data;
}

template <typename T>
double EmbeddingModel<T>::potentialEnergy(const EmbeddingData<T>& data, double t,
                                          const EvaluationInputs& inputs) const {
  const ForceInput<T> in{model_, data.bodies, data.q, data.qd, t, inputs};
  double energy = 0.0;
  for (const auto& element : elements_) energy += element->potentialEnergy(in);
  return energy;
}

template <typename T>
void EmbeddingModel<T>::setDecoupled(std::vector<int> coordinates) {
  decoupled_coordinates_ = std::move(coordinates);
}

template <typename T>
void EmbeddingModel<T>::solvePositions(EmbeddingData<T>& data, double t,
                                       const EvaluationInputs& inputs) const {
  solveLoopPositions(data, t, inputs.u);
  for (std::size_t k = 0; k < data.bodies.size(); ++k)
    if (!in_loop_[k]) updateBodyMotion(model_, k, data.q, data.qd, data.bodies, inputs.u);
}

template <typename T>
void EmbeddingModel<T>::accelerations(EmbeddingData<T>& data, const VectorX<T>& q_independent,
                                      const VectorX<T>& qd_independent, double t, VectorX<T>& qdd,
                                      const EvaluationInputs& inputs) const {
  ++data.statistics.evaluations;
  const int n = model_.coordinateCount(), m = model_.constraintEquationCount();
  const int ni = static_cast<int>(data.independent.size());
  if constexpr (std::is_same_v<T, double>) {
    // Predictor for Newton's warm start, from the last evaluation's linearization and
    // its constraint curvature: Δq_d = −B_d⁻¹B_i·Δq_i + B_d⁻¹g·Δt + ½γ_D·Δt², with
    // γ_D = B_d⁻¹γ. The last term is q̈_d's part that −E·Δq_i does not carry, exact to
    // second order for a step along q̇ (each RK4 stage's, and Euler's). Newton then
    // usually needs no step.
    data.step_i.resize(ni);
    if (m > 0 && data.predictor_valid) {
      for (int k = 0; k < ni; ++k)
        data.step_i[k] = q_independent[k] - data.q[data.independent[static_cast<std::size_t>(k)]];
      data.step_m.noalias() = data.dep_of_ind.lazyProduct(data.step_i);
      const double dt = t - data.last_time;
      for (std::size_t k = 0; k < data.dependent.size(); ++k)
        data.q[data.dependent[k]] += data.dep_time_rate[static_cast<Eigen::Index>(k)] * dt -
                                     data.step_m[static_cast<Eigen::Index>(k)] +
                                     0.5 * data.gamma_d[data.dependent[k]] * dt * dt;
    }
  }
  for (std::size_t k = 0; k < data.independent.size(); ++k) {
    data.q[data.independent[k]] = q_independent[static_cast<Eigen::Index>(k)];
    data.qd[data.independent[k]] = qd_independent[static_cast<Eigen::Index>(k)];
  }
  solveLoopPositions(data, t, inputs.u);
  if (m > 0) {
    // B at the solved pose: solvePositions' last evaluation was there. One solve gives
    // E = B_d⁻¹B_i and B_d⁻¹g, then q̇_d = B_d⁻¹g − E·q̇_i.
    // Only E's structurally nonzero columns are solved for; the others are exact zeros.
    factorDependent(data, t);
    const std::vector<int>& active = data.pattern.e_active_columns;
    const auto na = static_cast<Eigen::Index>(active.size());
    data.bi_g.resize(m, na + 1);
    for (Eigen::Index k = 0; k < na; ++k)
      data.bi_g.col(k) = data.constraints.B.col(
          data.independent[static_cast<std::size_t>(active[static_cast<std::size_t>(k)])]);
    data.bi_g.col(na) = data.constraints.g;
    solveInto(data, data.lu, data.bi_g, data.dep_solution);
    data.dep_of_ind.setZero(m, ni);
    for (Eigen::Index k = 0; k < na; ++k)
      data.dep_of_ind.col(active[static_cast<std::size_t>(k)]) = data.dep_solution.col(k);
    data.dep_time_rate = data.dep_solution.col(na);
    data.qd_dep = data.dep_time_rate;
    data.qd_dep.noalias() -= data.dep_of_ind.lazyProduct(qd_independent);
    for (std::size_t k = 0; k < data.dependent.size(); ++k)
      data.qd[data.dependent[k]] = data.qd_dep[static_cast<Eigen::Index>(k)];
  }
  // With constraints, the loop bodies' poses are those of Newton's last pass and only
  // their velocities are new; the other bodies get their whole motion once, here.
  // Without constraints, nothing has been computed yet.
  if (m > 0) {
    for (std::size_t k = 0; k < data.bodies.size(); ++k)
      if (in_loop_[k])
        updateBodyVelocities(model_, k, data.q, data.qd, data.bodies, inputs.u);
      else
        updateBodyMotion(model_, k, data.q, data.qd, data.bodies, inputs.u);
    // Φ, g and γ at the new speeds; B (same pose) stays from solvePositions. γ_D = B_d⁻¹γ.
    evaluateConstraints(model_, data.bodies, data.q, t, inputs.u, data.constraints, false, false);
    data.step_m = data.constraints.g;
    data.step_m.noalias() -= data.constraints.B.lazyProduct(data.qd);
    data.statistics.last_velocity_residual = maxAbs(data.step_m);
    solveInto(data, data.lu, data.constraints.gamma, data.qd_dep);
  } else {
    updateBodyMotion(model_, data.q, data.qd, data.bodies, inputs.u);
    data.dep_of_ind.resize(0, ni);
    data.qd_dep.resize(0);
  }
  data.generalized.setZero(n);
  for (auto& load : data.loads) load = BodyLoad<T>{};
  const ForceInput<T> in{model_, data.bodies, data.q, data.qd, t, inputs};
  data.state_rates.setZero(static_cast<Eigen::Index>(inputs.x.size()));
  ForceOutput<T> out{data.loads, data.generalized, data.state_rates};
  for (const auto& element : elements_) element->apply(in, out);
  // [A] and {R} body by body on the embedded columns (B_di = [I; −E], γ_d = [0; γ_D]).
  assembleEmbeddedKane(model_, data.pattern, data.independent, data.dependent, data.bodies,
                       data.loads, data.generalized, data.dep_of_ind, data.qd_dep,
                       data.decoupled_flags, data.reduced_mass, data.reduced_rhs, data.kane);
  // γ_d in full order, for fullAccelerations().
  data.gamma_d.setZero(n);
  for (std::size_t r = 0; r < data.dependent.size(); ++r)
    data.gamma_d[data.dependent[r]] = data.qd_dep[static_cast<Eigen::Index>(r)];
  if constexpr (std::is_same_v<T, double>) {
    // For the next call's predictor, E and B_d⁻¹g (the constraints' own time rate) stay.
    data.last_time = t;
    data.predictor_valid = m > 0;
  }
  solveReduced(data, qdd);
}

template <typename T>
void EmbeddingModel<T>::fullAccelerations(const EmbeddingData<T>& data,
                                          const VectorX<T>& qdd_independent,
                                          VectorX<T>& out) const {
  if (model_.constraintEquationCount() == 0) {
    out.setZero(model_.coordinateCount());
    for (std::size_t k = 0; k < data.independent.size(); ++k)
      out[data.independent[k]] = qdd_independent[static_cast<Eigen::Index>(k)];
    return;
  }
  // q̈_I = q̈_i and q̈_D = γ_D − E·q̈_i.
  out = data.gamma_d;
  for (std::size_t k = 0; k < data.independent.size(); ++k)
    out[data.independent[k]] = qdd_independent[static_cast<Eigen::Index>(k)];
  for (std::size_t r = 0; r < data.dependent.size(); ++r)
    out[data.dependent[r]] -=
        data.dep_of_ind.row(static_cast<Eigen::Index>(r)).dot(qdd_independent);
}

template <typename T>
void EmbeddingModel<T>::solveLoopPositions(EmbeddingData<T>& data, double t, ValueView u) const {
  const int m = model_.constraintEquationCount();
  if (m == 0) return;
  for (int iteration = 0;; ++iteration) {
    // After the first pass only q_d changes, so only the bodies it moves are updated.
    updateBodyMotions(data, iteration == 0 ? in_loop_ : data.newton_moving, u);
    evaluateConstraints(model_, data.bodies, data.q, t, u, data.constraints);
    const double residual = maxAbs(data.constraints.phi);
    data.statistics.last_position_residual = residual;
    if (residual <= options_.position_tolerance) {
      // With dual numbers, convergence of the values says nothing about the derivative
      // parts: one more Newton step from the converged point sets them exactly,
      // ∂q_d = −B_d⁻¹ ∂Φ (the implicit-function theorem).
      if constexpr (!std::is_same_v<T, double>) {
        factorDependent(data, t);
        solveInto(data, data.lu, data.constraints.phi, data.step_m);
        for (std::size_t k = 0; k < data.dependent.size(); ++k)
          data.q[data.dependent[k]] -= data.step_m[static_cast<Eigen::Index>(k)];
        updateBodyMotions(data, data.newton_moving, u);
        evaluateConstraints(model_, data.bodies, data.q, t, u, data.constraints);
      }
      return;
    }
    if (iteration == options_.max_newton_iterations || !std::isfinite(residual))
      throw std::runtime_error(
          "the constraints could not be solved at t = " + fmt::format("{:g}", t) +
          " s: |Phi| = " + fmt::format("{:g}", residual) + " after " + std::to_string(iteration) +
          " Newton iterations");
    factorDependent(data, t);
    solveInto(data, data.lu, data.constraints.phi, data.step_m);
    for (std::size_t k = 0; k < data.dependent.size(); ++k)
      data.q[data.dependent[k]] -= data.step_m[static_cast<Eigen::Index>(k)];
    ++data.statistics.newton_iterations;
  }
}

template <typename T>
void EmbeddingModel<T>::updateBodyMotions(EmbeddingData<T>& data, const std::vector<bool>& which,
                                          ValueView u) const {
  for (std::size_t k = 0; k < data.bodies.size(); ++k)
    if (which[k]) updateBodyMotion(model_, k, data.q, data.qd, data.bodies, u);
}

template <typename T>
double EmbeddingModel<T>::maxAbs(const VectorX<T>& v) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) worst = std::max(worst, std::abs(scalarOf(v[i])));
  return worst;
}

template <typename T>
std::pair<MatrixX<T>, VectorX<T>> EmbeddingModel<T>::fullKane(const EmbeddingData<T>& data) const {
  std::pair<MatrixX<T>, VectorX<T>> a_f;
  KaneScratch<T> scratch;
  assembleKane(model_, data.bodies, data.loads, data.generalized, a_f.first, a_f.second, scratch);
  return a_f;
}

template <typename T>
VectorX<T> EmbeddingModel<T>::constraintMultipliers(const EmbeddingData<T>& data,
                                                    const VectorX<T>& qdd) const {
  MultiplierWorkspace<T> workspace;
  VectorX<T> lambda;
  constraintMultipliers(data, qdd, workspace, lambda);
  return lambda;
}

template <typename T>
void EmbeddingModel<T>::constraintMultipliers(const EmbeddingData<T>& data, const VectorX<T>& qdd,
                                              MultiplierWorkspace<T>& w, VectorX<T>& lambda) const {
  assembleKane(model_, data.bodies, data.loads, data.generalized, w.mass, w.rhs, w.scratch);
  w.residual.resize(qdd.size());
  w.residual.noalias() = w.mass * qdd;
  w.residual -= w.rhs;
  const auto m = static_cast<Eigen::Index>(data.dependent.size());
  w.b_d_transposed.resize(m, m);
  w.residual_d.resize(m);
  for (Eigen::Index r = 0; r < m; ++r) {
    const int coordinate = data.dependent[static_cast<std::size_t>(r)];
    w.residual_d[r] = w.residual[coordinate];
    w.b_d_transposed.row(r) = data.constraints.B.col(coordinate).transpose();
  }
  if (w.lu.rows() != m) w.lu = Eigen::PartialPivLU<MatrixX<T>>(m);
  w.lu.compute(w.b_d_transposed);
  lambda.resize(m);
  lambda = w.lu.solve(w.residual_d);
}

template <typename T>
void EmbeddingModel<T>::gatherColumns(const MatrixX<T>& b, const std::vector<int>& columns,
                                      MatrixX<T>& out) {
  out.resize(b.rows(), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t k = 0; k < columns.size(); ++k)
    out.col(static_cast<Eigen::Index>(k)) = b.col(columns[k]);
}

template <typename T>
void EmbeddingModel<T>::solveReduced(EmbeddingData<T>& data, VectorX<T>& qdd) const {
  if (data.decoupled.empty()) {
    solveSpd(data, data.reduced_mass, data.reduced_rhs, qdd);
    return;
  }
  const auto nc = static_cast<Eigen::Index>(data.coupled.size());
  data.coupled_mass.resize(nc, nc);
  data.coupled_rhs.resize(nc);
  for (Eigen::Index j = 0; j < nc; ++j) {
    data.coupled_rhs[j] = data.reduced_rhs[data.coupled[static_cast<std::size_t>(j)]];
    for (Eigen::Index i = 0; i < nc; ++i)
      data.coupled_mass(i, j) = data.reduced_mass(data.coupled[static_cast<std::size_t>(i)],
                                                  data.coupled[static_cast<std::size_t>(j)]);
  }
  solveSpd(data, data.coupled_mass, data.coupled_rhs, data.coupled_qdd);
  qdd.resize(data.reduced_rhs.size());
  for (Eigen::Index j = 0; j < nc; ++j)
    qdd[data.coupled[static_cast<std::size_t>(j)]] = data.coupled_qdd[j];
  for (int d : data.decoupled) {
    if (!(scalarOf(data.reduced_mass(d, d)) > 0.0))
      throw std::runtime_error(
          "the reduced mass matrix is not positive definite (a decoupled coordinate's diagonal)");
    qdd[d] = data.reduced_rhs[d] / data.reduced_mass(d, d);
  }
}

template <typename T>
void EmbeddingModel<T>::solveSpd(EmbeddingData<T>& data, const MatrixX<T>& a, const VectorX<T>& b,
                                 VectorX<T>& x) const {
  data.llt.compute(a);
  if (data.llt.info() != Eigen::Success)
    throw std::runtime_error("the reduced mass matrix is not positive definite");
  solveInto(data, data.llt, b, x);
}

template <typename T>
template <typename Decomposition, typename Rhs, typename Out>
void EmbeddingModel<T>::solveInto(EmbeddingData<T>& data, const Decomposition& d, const Rhs& rhs,
                                  Out& out) const {
  if constexpr (std::is_same_v<T, double>) {
    out.noalias() = d.solve(rhs);
  } else {
    const Eigen::Index n = d.rows();
    data.inverse = d.solve(MatrixX<T>::Identity(n, n));
    out.noalias() = data.inverse * rhs;
  }
}

template <typename T>
void EmbeddingModel<T>::locateDecoupled(EmbeddingData<T>& data) const {
  data.decoupled.clear();
  for (int q : decoupled_coordinates_) {
    const auto at = std::find(data.independent.begin(), data.independent.end(), q);
    if (at == data.independent.end())
      throw std::invalid_argument("coordinate " + std::to_string(q) +
                                  " is not independent, so it cannot be decoupled");
    data.decoupled.push_back(static_cast<int>(at - data.independent.begin()));
  }
  data.decoupled_flags.assign(data.independent.size(), 0);
  for (int d : data.decoupled) data.decoupled_flags[static_cast<std::size_t>(d)] = 1;
  data.coupled.clear();
  for (std::size_t k = 0; k < data.independent.size(); ++k)
    if (!data.decoupled_flags[k]) data.coupled.push_back(static_cast<int>(k));
}

template <typename T>
void EmbeddingModel<T>::setPartition(EmbeddingData<T>& data, std::vector<int> independent) const {
  const int n = model_.coordinateCount();
  std::vector<bool> is_independent(static_cast<std::size_t>(n), false);
  for (int i : independent) {
    if (i < 0 || i >= n || is_independent[static_cast<std::size_t>(i)])
      throw std::invalid_argument("independent coordinate " + std::to_string(i) +
                                  " is out of range or repeated");
    is_independent[static_cast<std::size_t>(i)] = true;
  }
  data.independent = std::move(independent);
  data.predictor_valid = false;
  data.dependent.clear();
  for (int i = 0; i < n; ++i)
    if (!is_independent[static_cast<std::size_t>(i)]) data.dependent.push_back(i);
  data.pattern = embeddingPattern(model_, data.independent, data.dependent);
  // The loop bodies that Newton moves: those with a dependent coordinate in their support.
  data.newton_moving.assign(model_.bodies().size(), false);
  for (std::size_t k = 0; k < model_.bodies().size(); ++k)
    for (int c : model_.bodies()[k].support)
      if (in_loop_[k] && !is_independent[static_cast<std::size_t>(c)]) data.newton_moving[k] = true;
}

template <typename T>
double EmbeddingModel<T>::pivotRatio(const EmbeddingData<T>& data) const {
  const auto& lu = data.lu.matrixLU();
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (Eigen::Index i = 0; i < lu.rows(); ++i)
    smallest = std::min(smallest, std::abs(scalarOf(lu(i, i))));
  for (Eigen::Index j = 0; j < data.constraints.B.cols(); ++j)
    for (Eigen::Index i = 0; i < data.constraints.B.rows(); ++i)
      largest = std::max(largest, std::abs(scalarOf(data.constraints.B(i, j))));
  return largest > 0.0 ? smallest / largest : 0.0;
}

template <typename T>
void EmbeddingModel<T>::factorDependent(EmbeddingData<T>& data, double t) const {
  gatherColumns(data.constraints.B, data.dependent, data.bd);
  data.lu.compute(data.bd);
  if (!(pivotRatio(data) >= options_.singular_pivot_ratio))
    throw std::runtime_error(
        "B_d is singular at t = " + fmt::format("{:g}", t) +
        " s: the constraints are redundant, or the mechanism is at a dead point for this "
        "choice of independent coordinates");
}

template <typename T>
double EmbeddingModel<T>::reciprocalCondition(EmbeddingData<T>& data) const {
  const Eigen::Index m = data.lu.rows();
  data.identity.setIdentity(m, m);
  solveInto(data, data.lu, data.identity,
            data.bd_inverse);  // not data.inverse: solveInto uses it for Jets
  auto oneNorm = [](const MatrixX<T>& a) {
    double worst = 0.0;
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      double column = 0.0;
      for (Eigen::Index i = 0; i < a.rows(); ++i) column += std::abs(scalarOf(a(i, j)));
      worst = std::max(worst, column);
    }
    return worst;
  };
  const double product = oneNorm(data.constraints.B) * oneNorm(data.bd_inverse);
  return product > 0.0 && std::isfinite(product) ? 1.0 / product : 0.0;
}

template <typename T>
bool EmbeddingModel<T>::repartition(EmbeddingData<T>& data, double t,
                                    const EvaluationInputs& inputs) const {
  if (model_.constraintEquationCount() == 0) return false;
  if (data.statistics.evaluations == 0) {  // nothing factored yet
    updateBodyMotion(model_, data.q, data.qd, data.bodies, inputs.u);
    evaluateConstraints(model_, data.bodies, data.q, t, inputs.u, data.constraints);
    factorDependent(data, t);
  }
  // B and the factored B_d are those of the last evaluation, at data.q.
  data.last_rcond = reciprocalCondition(data);
  if (data.last_rcond >= options_.min_reciprocal_condition) return false;
  const Eigen::MatrixXd values =
      data.constraints.B.unaryExpr([](const T& x) { return scalarOf(x); });
  const Eigen::FullPivLU<Eigen::MatrixXd> full(values);
  const auto& columns = full.permutationQ().indices();
  std::vector<int> independent;
  for (Eigen::Index k = model_.constraintEquationCount(); k < columns.size(); ++k)
    independent.push_back(columns[k]);
  std::sort(independent.begin(), independent.end());
  std::vector<int> current = data.independent;
  std::sort(current.begin(), current.end());
  if (independent == current) return false;
  for (int q : decoupled_coordinates_)
    if (std::find(independent.begin(), independent.end(), q) == independent.end())
      throw std::runtime_error("B_d is ill-conditioned at t = " + fmt::format("{:g}", t) +
                               " s, and the better partition "
                               "would make the decoupled coordinate " +
                               std::to_string(q) + " dependent");
  setPartition(data, std::move(independent));
  locateDecoupled(data);
  ++data.statistics.repartitions;
  return true;
}

}  // namespace steercal::dynamics

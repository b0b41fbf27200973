#pragma once
// Kane's equations in relative coordinates (DESIGN §4, paper eq. 1–9):
//   a(q)·q̈ = f(q, q̇, t) − b(q, q̇)·q̇,
//   a = Σ_k m_k V_kᵀV_k + W_kᵀ I_k W_k,
//   f − b q̇ = Σ_k V_kᵀ(F_k − m_k a_k,bias) + W_kᵀ(T_k − I_k α_k,bias − ω_k × I_k ω_k),
// with V_k the partial velocities of body k's centre of mass, W_k its partial angular
// velocities, and the bias accelerations those at q̈ = 0. This routine returns the
// right-hand side with the velocity-product terms already folded in.

#include "steercal/dynamics/mbs/embedding_pattern.hpp"
#include "steercal/dynamics/mbs/kinematics.hpp"

namespace steercal::dynamics {

/// External force and torque on one body, applied at its centre of mass, ground frame.
template <typename T>
struct BodyLoad {
  Vector3<T> force = Vector3<T>::Zero();
  Vector3<T> torque = Vector3<T>::Zero();
};

/// Adds a force acting at a point fixed in a body (body frame coordinates) to that body's
/// load at its centre of mass: the force, and its moment about the centre of mass.
template <typename T>
void addPointForce(const Model& model, const std::vector<BodyMotion<T>>& bodies, const BodyPoint& at,
                   const Vector3<T>& force, std::vector<BodyLoad<T>>& loads) {
  if (at.body == kGround) return;
  const auto k = static_cast<std::size_t>(at.body);
  const Vector3<T> arm = bodies[k].rotation * (at.point - model.bodies()[k].com).template cast<T>();
  loads[k].force += force;
  loads[k].torque += arm.cross(force);
}


/// Scratch space of the assemblies, sized on first use. A body's packed columns are 6-vectors
/// [ṽ of the centre of mass; w̃], so that each entry of a is one contiguous 6-vector dot.
template <typename T>
struct KaneScratch {
  Eigen::Matrix<T, 6, Eigen::Dynamic> jacobian, inertia_jacobian;  // J̃ and diag(m, I)·J̃
  Eigen::Matrix<T, 6, Eigen::Dynamic> dependent;                   // a body's dependent columns
};

namespace detail {

/// A body's centre-of-mass offset (ground axes), its inertia in the ground frame, and the
/// applied minus inertial force and torque at q̈ = 0 on top of extra bias accelerations of
/// the centre of mass and the body (the embedding's γ_d terms).
template <typename T>
struct BodyInertialTerms {
  Vector3<T> rho;
  Eigen::Matrix<T, 6, 1> wrench;  // [force; torque]
  Matrix3<T> inertia;
  T mass;
};

template <typename T>
BodyInertialTerms<T> bodyInertialTerms(const Model& model, std::size_t k, const BodyMotion<T>& b, const BodyLoad<T>& load,
                                       const Eigen::Matrix<T, 6, 1>& extra) {
  const Body& body = model.bodies()[k];
  BodyInertialTerms<T> terms;
  terms.rho = b.rotation * body.com.template cast<T>();
  terms.inertia = b.rotation * body.inertia.template cast<T>() * b.rotation.transpose();
  terms.mass = T(body.mass);
  const Vector3<T> accel =
      b.accel_bias + b.alpha_bias.cross(terms.rho) + b.omega.cross(b.omega.cross(terms.rho)) + extra.template head<3>();
  terms.wrench.template head<3>() = load.force + terms.mass * (model.gravity.template cast<T>() - accel);
  terms.wrench.template tail<3>() =
      load.torque - terms.inertia * (b.alpha_bias + extra.template tail<3>()) - b.omega.cross(terms.inertia * b.omega);
  return terms;
}

/// Column c of a body's [V of its centre of mass; W], with the centre of mass at ρ from the
/// body origin: V_com = V − [ρ]×W.
template <typename T, typename Column>
void packColumn(const BodyMotion<T>& b, const Vector3<T>& rho, int c, Column&& out) {
  const Vector3<T> w = b.W.col(c);
  out.template head<3>() = b.V.col(c) - rho.cross(w);
  out.template tail<3>() = w;
}

/// Adds one body's Σ m·ṽᵢ·ṽⱼ + w̃ᵢ·I·w̃ⱼ and ṽⱼ·F + w̃ⱼ·T on its packed columns (the first s
/// of scratch.jacobian, output indices `index`, ascending) to the upper triangle of `mass`
/// and to `rhs`. With `decoupled` (per output index, or empty), the coupling terms of
/// decoupled coordinates are skipped and only their diagonal is kept (Model 3, paper §3).
template <typename T>
void accumulateBody(const BodyInertialTerms<T>& terms, Eigen::Index s, const int* index, const std::vector<bool>& decoupled,
                    KaneScratch<T>& scratch, MatrixX<T>& mass, VectorX<T>& rhs) {
  const auto jacobian = scratch.jacobian.leftCols(s);
  auto inertia_jacobian = scratch.inertia_jacobian.leftCols(s);
  inertia_jacobian.template topRows<3>() = terms.mass * jacobian.template topRows<3>();
  // Coefficient-wise (lazy) product: small, and free of the GEMM path's temporaries.
  inertia_jacobian.template bottomRows<3>().noalias() = terms.inertia.lazyProduct(jacobian.template bottomRows<3>());
  auto isDecoupled = [&](int c) { return !decoupled.empty() && decoupled[static_cast<std::size_t>(c)]; };
  // The upper triangle only (the index is ascending, so i ≤ j is a column at or right of
  // the row); the caller mirrors it.
  for (Eigen::Index j = 0; j < s; ++j) {
    const int cj = index[j];
    rhs[cj] += jacobian.col(j).dot(terms.wrench);
    if (isDecoupled(cj)) {
      mass(cj, cj) += jacobian.col(j).dot(inertia_jacobian.col(j));
      continue;
    }
    for (Eigen::Index i = 0; i <= j; ++i)
      if (!isDecoupled(index[i])) mass(index[i], cj) += jacobian.col(i).dot(inertia_jacobian.col(j));
  }
}

template <typename T>
void mirrorUpperTriangle(MatrixX<T>& mass) {
  for (Eigen::Index j = 0; j < mass.cols(); ++j)
    for (Eigen::Index i = j + 1; i < mass.rows(); ++i) mass(i, j) = mass(j, i);
}

template <typename T>
void sizeScratch(KaneScratch<T>& scratch, Eigen::Index columns, Eigen::Index dependent) {
  scratch.jacobian.resize(6, columns);
  scratch.inertia_jacobian.resize(6, columns);
  scratch.dependent.resize(6, dependent);
}

}  // namespace detail

/// Accumulates a (n × n) and f − b q̇ (n). `loads` has one entry per body (gravity is added
/// here, not in `loads`); `generalized` is added to f as is. Each body contributes on its
/// support columns only (Body::support), which is what keeps a 28-coordinate vehicle cheap.
/// Allocates nothing once the outputs and the scratch have their sizes.
template <typename T>
void assembleKane(const Model& model, const std::vector<BodyMotion<T>>& bodies,
                  const std::vector<BodyLoad<T>>& loads, const VectorX<T>& generalized, MatrixX<T>& mass,
                  VectorX<T>& rhs, KaneScratch<T>& scratch) {
  const int n = model.coordinateCount();
  mass.setZero(n, n);
  rhs = generalized;
  detail::sizeScratch(scratch, n, 0);
  for (std::size_t k = 0; k < model.bodies().size(); ++k) {
    const std::vector<int>& support = model.bodies()[k].support;
    const detail::BodyInertialTerms<T> terms =
        detail::bodyInertialTerms(model, k, bodies[k], loads[k], Eigen::Matrix<T, 6, 1>::Zero().eval());
    const auto s = static_cast<Eigen::Index>(support.size());
    for (Eigen::Index i = 0; i < s; ++i)
      detail::packColumn(bodies[k], terms.rho, support[static_cast<std::size_t>(i)], scratch.jacobian.col(i));
    detail::accumulateBody(terms, s, support.data(), {}, scratch, mass, rhs);
  }
  detail::mirrorUpperTriangle(mass);
}

/// The embedded equations directly (DESIGN §4, paper eq. 15–18): [A] = B_diᵀ·a·B_di and
/// {R} = B_diᵀ(f − b q̇ − a γ_d), as sums over the bodies of their partial velocities in the
/// independent speeds, Ṽ = V_I − V_D·E, with q̈_D = γ_D − E·q̈_i in their bias accelerations.
/// `e` is E = B_d⁻¹B_i (dependent × independent), `gamma_dependent` is γ_D = B_d⁻¹γ, both in
/// the orders of `pattern`'s partition. [A] and {R} are in the independent set's order.
/// `decoupled` flags the independent positions whose coupling terms are left out (or is
/// empty). Allocates nothing once the outputs and the scratch have their sizes.
template <typename T>
void assembleEmbeddedKane(const Model& model, const EmbeddingPattern& pattern, const std::vector<int>& independent,
                          const std::vector<int>& dependent, const std::vector<BodyMotion<T>>& bodies,
                          const std::vector<BodyLoad<T>>& loads, const VectorX<T>& generalized, const MatrixX<T>& e,
                          const VectorX<T>& gamma_dependent, const std::vector<bool>& decoupled, MatrixX<T>& mass,
                          VectorX<T>& rhs, KaneScratch<T>& scratch) {
  const auto ni = static_cast<Eigen::Index>(independent.size());
  mass.setZero(ni, ni);
  rhs.resize(ni);
  // B_diᵀ applied to the generalized forces: f_I − Eᵀ f_D.
  for (Eigen::Index j = 0; j < ni; ++j) {
    rhs[j] = generalized[independent[static_cast<std::size_t>(j)]];
    for (std::size_t r = 0; r < dependent.size(); ++r) rhs[j] -= e(static_cast<Eigen::Index>(r), j) * generalized[dependent[r]];
  }
  detail::sizeScratch(scratch, ni, static_cast<Eigen::Index>(dependent.size()));
  for (std::size_t k = 0; k < model.bodies().size(); ++k) {
    const EmbeddedBodyColumns& columns = pattern.bodies[k];
    const BodyMotion<T>& b = bodies[k];
    const Vector3<T> rho = b.rotation * model.bodies()[k].com.template cast<T>();
    // The dependent columns, and what γ_D adds to the accelerations: J·q̈ = J̃·q̈_i + J_D·γ_D.
    const auto nd = static_cast<Eigen::Index>(columns.dependent.size());
    Eigen::Matrix<T, 6, 1> extra = Eigen::Matrix<T, 6, 1>::Zero();
    for (Eigen::Index t = 0; t < nd; ++t) {
      detail::packColumn(b, rho, columns.dependent[static_cast<std::size_t>(t)], scratch.dependent.col(t));
      extra += scratch.dependent.col(t) * gamma_dependent[columns.dependent_row[static_cast<std::size_t>(t)]];
    }
    const detail::BodyInertialTerms<T> terms = detail::bodyInertialTerms(model, k, b, loads[k], extra);
    const auto s = static_cast<Eigen::Index>(columns.columns.size());
    for (Eigen::Index i = 0; i < s; ++i) {
      // In 3-vector locals: the halves are read as they were written (a 6-vector's middle
      // packet would straddle two stores and stall their forwarding).
      Vector3<T> v = Vector3<T>::Zero(), w = Vector3<T>::Zero();
      const int source = columns.source[static_cast<std::size_t>(i)];
      if (source >= 0) {
        w = b.W.col(source);
        v = b.V.col(source) - rho.cross(w);
      }
      const int position = columns.columns[static_cast<std::size_t>(i)];
      for (Eigen::Index t = 0; t < nd; ++t) {
        const T factor = e(columns.dependent_row[static_cast<std::size_t>(t)], position);
        v -= factor * scratch.dependent.col(t).template head<3>();
        w -= factor * scratch.dependent.col(t).template tail<3>();
      }
      scratch.jacobian.col(i) << v, w;
    }
    detail::accumulateBody(terms, s, columns.columns.data(), decoupled, scratch, mass, rhs);
  }
  detail::mirrorUpperTriangle(mass);
}

}  // namespace steercal::dynamics

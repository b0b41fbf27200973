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

/// Scratch space of the assemblies, sized on first use.
template <typename T>
struct KaneScratch {
  Matrix3X<T> v_com, w, inertia_w, v_dependent, w_dependent;
};

namespace detail {

/// A body's centre-of-mass offset (ground axes), its inertia in the ground frame, and the
/// applied minus inertial force and torque at q̈ = 0 on top of extra bias accelerations of
/// the centre of mass and the body (the embedding's γ_d terms).
template <typename T>
struct BodyInertialTerms {
  Vector3<T> rho, force, torque;
  Matrix3<T> inertia;
  T mass;
};

template <typename T>
BodyInertialTerms<T> bodyInertialTerms(const Model& model, std::size_t k, const BodyMotion<T>& b, const BodyLoad<T>& load,
                                       const Vector3<T>& extra_accel, const Vector3<T>& extra_alpha) {
  const Body& body = model.bodies()[k];
  BodyInertialTerms<T> terms;
  terms.rho = b.rotation * body.com.template cast<T>();
  terms.inertia = b.rotation * body.inertia.template cast<T>() * b.rotation.transpose();
  terms.mass = T(body.mass);
  const Vector3<T> accel = b.accel_bias + b.alpha_bias.cross(terms.rho) + b.omega.cross(b.omega.cross(terms.rho)) + extra_accel;
  terms.force = load.force + terms.mass * (model.gravity.template cast<T>() - accel);
  terms.torque = load.torque - terms.inertia * (b.alpha_bias + extra_alpha) - b.omega.cross(terms.inertia * b.omega);
  return terms;
}

/// Adds one body's Σ m·ṽᵢ·ṽⱼ + w̃ᵢ·I·w̃ⱼ and ṽⱼ·F + w̃ⱼ·T on its packed columns (3 × s each,
/// output indices `index`, ascending) to the upper triangle of `mass` and to `rhs`.
template <typename T>
void accumulateBody(const BodyInertialTerms<T>& terms, Eigen::Index s, const int* index, KaneScratch<T>& scratch,
                    MatrixX<T>& mass, VectorX<T>& rhs) {
  const auto v_com = scratch.v_com.leftCols(s);
  const auto w = scratch.w.leftCols(s);
  auto inertia_w = scratch.inertia_w.leftCols(s);
  // Coefficient-wise (lazy) product: small, and free of the GEMM path's temporaries.
  inertia_w.noalias() = terms.inertia.lazyProduct(w);
  // The upper triangle only (the index is ascending, so i ≤ j is a column at or right of
  // the row); the caller mirrors it.
  for (Eigen::Index j = 0; j < s; ++j) {
    const int cj = index[j];
    rhs[cj] += v_com.col(j).dot(terms.force) + w.col(j).dot(terms.torque);
    const Vector3<T> mv = terms.mass * v_com.col(j);
    for (Eigen::Index i = 0; i <= j; ++i) mass(index[i], cj) += v_com.col(i).dot(mv) + w.col(i).dot(inertia_w.col(j));
  }
}

template <typename T>
void mirrorUpperTriangle(MatrixX<T>& mass) {
  for (Eigen::Index j = 0; j < mass.cols(); ++j)
    for (Eigen::Index i = j + 1; i < mass.rows(); ++i) mass(i, j) = mass(j, i);
}

template <typename T>
void sizeScratch(KaneScratch<T>& scratch, Eigen::Index columns, Eigen::Index dependent) {
  scratch.v_com.resize(3, columns);
  scratch.w.resize(3, columns);
  scratch.inertia_w.resize(3, columns);
  scratch.v_dependent.resize(3, dependent);
  scratch.w_dependent.resize(3, dependent);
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
  const Vector3<T> zero = Vector3<T>::Zero();
  for (std::size_t k = 0; k < model.bodies().size(); ++k) {
    const std::vector<int>& support = model.bodies()[k].support;
    const BodyMotion<T>& b = bodies[k];
    const detail::BodyInertialTerms<T> terms = detail::bodyInertialTerms(model, k, b, loads[k], zero, zero);
    const auto s = static_cast<Eigen::Index>(support.size());
    for (Eigen::Index i = 0; i < s; ++i) {
      const int c = support[static_cast<std::size_t>(i)];
      scratch.w.col(i) = b.W.col(c);
      scratch.v_com.col(i) = b.V.col(c) - terms.rho.cross(Vector3<T>(b.W.col(c)));
    }
    detail::accumulateBody(terms, s, support.data(), scratch, mass, rhs);
  }
  detail::mirrorUpperTriangle(mass);
}

/// The embedded equations directly (DESIGN §4, paper eq. 15–18): [A] = B_diᵀ·a·B_di and
/// {R} = B_diᵀ(f − b q̇ − a γ_d), as sums over the bodies of their partial velocities in the
/// independent speeds, Ṽ = V_I − V_D·E, with q̈_D = γ_D − E·q̈_i in their bias accelerations.
/// `e` is E = B_d⁻¹B_i (dependent × independent), `gamma_dependent` is γ_D = B_d⁻¹γ, both in
/// the orders of `pattern`'s partition. [A] and {R} are in the independent set's order.
/// Allocates nothing once the outputs and the scratch have their sizes.
template <typename T>
void assembleEmbeddedKane(const Model& model, const EmbeddingPattern& pattern, const std::vector<int>& independent,
                          const std::vector<int>& dependent, const std::vector<BodyMotion<T>>& bodies,
                          const std::vector<BodyLoad<T>>& loads, const VectorX<T>& generalized, const MatrixX<T>& e,
                          const VectorX<T>& gamma_dependent, MatrixX<T>& mass, VectorX<T>& rhs, KaneScratch<T>& scratch) {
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
    // The dependent columns of the centre of mass's V and of W, and what γ_D adds to its
    // accelerations.
    const auto nd = static_cast<Eigen::Index>(columns.dependent.size());
    Vector3<T> extra_accel = Vector3<T>::Zero(), extra_alpha = Vector3<T>::Zero();
    for (Eigen::Index t = 0; t < nd; ++t) {
      const int c = columns.dependent[static_cast<std::size_t>(t)];
      scratch.w_dependent.col(t) = b.W.col(c);
      scratch.v_dependent.col(t) = b.V.col(c) - rho.cross(Vector3<T>(b.W.col(c)));
      const T gamma = gamma_dependent[columns.dependent_row[static_cast<std::size_t>(t)]];
      extra_accel += scratch.v_dependent.col(t) * gamma;
      extra_alpha += scratch.w_dependent.col(t) * gamma;
    }
    const detail::BodyInertialTerms<T> terms = detail::bodyInertialTerms(model, k, b, loads[k], extra_accel, extra_alpha);
    const auto s = static_cast<Eigen::Index>(columns.columns.size());
    for (Eigen::Index i = 0; i < s; ++i) {
      const int source = columns.source[static_cast<std::size_t>(i)];
      if (source >= 0) {
        scratch.w.col(i) = b.W.col(source);
        scratch.v_com.col(i) = b.V.col(source) - rho.cross(Vector3<T>(b.W.col(source)));
      } else {
        scratch.w.col(i).setZero();
        scratch.v_com.col(i).setZero();
      }
      const int column = columns.columns[static_cast<std::size_t>(i)];
      for (Eigen::Index t = 0; t < nd; ++t) {
        const T factor = e(columns.dependent_row[static_cast<std::size_t>(t)], column);
        scratch.w.col(i) -= scratch.w_dependent.col(t) * factor;
        scratch.v_com.col(i) -= scratch.v_dependent.col(t) * factor;
      }
    }
    detail::accumulateBody(terms, s, columns.columns.data(), scratch, mass, rhs);
  }
  detail::mirrorUpperTriangle(mass);
}

}  // namespace steercal::dynamics

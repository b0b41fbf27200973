#pragma once
// Kane's equations in relative coordinates (DESIGN §4, paper eq. 1–9):
//   a(q)·q̈ = f(q, q̇, t) − b(q, q̇)·q̇,
//   a = Σ_k m_k V_kᵀV_k + W_kᵀ I_k W_k,
//   f − b q̇ = Σ_k V_kᵀ(F_k − m_k a_k,bias) + W_kᵀ(T_k − I_k α_k,bias − ω_k × I_k ω_k),
// with V_k the partial velocities of body k's centre of mass, W_k its partial angular
// velocities, and the bias accelerations those at q̈ = 0. This routine returns the
// right-hand side with the velocity-product terms already folded in.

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

/// Scratch space of assembleKane, sized on first use.
template <typename T>
struct KaneScratch {
  Matrix3X<T> v_com, w, inertia_w;
};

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
  const Vector3<T> gravity = model.gravity.template cast<T>();
  scratch.v_com.resize(3, n);
  scratch.w.resize(3, n);
  scratch.inertia_w.resize(3, n);
  for (std::size_t k = 0; k < model.bodies().size(); ++k) {
    const Body& body = model.bodies()[k];
    const BodyMotion<T>& b = bodies[k];
    const std::vector<int>& support = body.support;
    const auto s = static_cast<Eigen::Index>(support.size());
    const Vector3<T> rho = b.rotation * body.com.template cast<T>();
    // The body's support columns, packed: V of the centre of mass, and W.
    auto v_com = scratch.v_com.leftCols(s);
    auto w = scratch.w.leftCols(s);
    for (Eigen::Index i = 0; i < s; ++i) {
      const int c = support[static_cast<std::size_t>(i)];
      w.col(i) = b.W.col(c);
      v_com.col(i) = b.V.col(c) - rho.cross(Vector3<T>(b.W.col(c)));
    }
    const Vector3<T> accel_bias = b.accel_bias + b.alpha_bias.cross(rho) + b.omega.cross(b.omega.cross(rho));
    const Matrix3<T> inertia = b.rotation * body.inertia.template cast<T>() * b.rotation.transpose();
    const T m = T(body.mass);
    auto inertia_w = scratch.inertia_w.leftCols(s);
    // Coefficient-wise (lazy) product: small, and free of the GEMM path's temporaries.
    inertia_w.noalias() = inertia.lazyProduct(w);
    const Vector3<T> force = loads[k].force + m * gravity - m * accel_bias;
    const Vector3<T> torque = loads[k].torque - inertia * b.alpha_bias - b.omega.cross(inertia * b.omega);
    // The upper triangle only (support is sorted, so i ≤ j is a column at or right of the
    // row); a is symmetric and is mirrored once at the end.
    for (Eigen::Index j = 0; j < s; ++j) {
      const int cj = support[static_cast<std::size_t>(j)];
      rhs[cj] += v_com.col(j).dot(force) + w.col(j).dot(torque);
      const Vector3<T> mv = m * v_com.col(j);
      for (Eigen::Index i = 0; i <= j; ++i)
        mass(support[static_cast<std::size_t>(i)], cj) += v_com.col(i).dot(mv) + w.col(i).dot(inertia_w.col(j));
    }
  }
  for (int j = 0; j < n; ++j)
    for (int i = j + 1; i < n; ++i) mass(i, j) = mass(j, i);
}

}  // namespace steercal::dynamics

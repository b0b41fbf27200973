#pragma once
// Kane's equations in relative coordinates (docs/dynamics.md, paper eq. 1–9):
//   a(q)·q̈ = f(q, q̇, t) − b(q, q̇)·q̇,
//   a = Σ_k m_k V_kᵀV_k + W_kᵀ I_k W_k,
//   f − b q̇ = Σ_k V_kᵀ(F_k − m_k a_k,bias) + W_kᵀ(T_k − I_k α_k,bias − ω_k × I_k ω_k),
// with V_k the partial velocities of body k's centre of mass, W_k its partial angular
// velocities, and the bias accelerations those at q̈ = 0. This routine returns the
// right-hand side with the velocity-product terms already folded in.

#include <algorithm>
#include <vector>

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
void addPointForce(const Model& model, const std::vector<BodyMotion<T>>& bodies,
                   const BodyPoint& at, const Vector3<T>& force, std::vector<BodyLoad<T>>& loads) {
  if (at.body == kGround) return;
  const auto k = static_cast<std::size_t>(at.body);
  const Vector3<T> arm = bodies[k].rotation * (at.point - model.bodies()[k].com).template cast<T>();
  loads[k].force += force;
  loads[k].torque += arm.cross(force);
}

namespace detail {

/// Inertia and wrench of one body, or of a composite of rigidly carried bodies, about a
/// reference point (the body's centre of mass): mass m, first moment h = Σ m_k·r_k, inertia
/// I about the point, and the applied minus inertial force and moment at q̈ = 0. For a
/// column (v of the point, w) its inertial image is [m·v − h × w; h × v + I·w].
template <typename T>
struct Composite {
  T mass = T(0.0);
  Vector3<T> first_moment = Vector3<T>::Zero();
  Matrix3<T> inertia = Matrix3<T>::Zero();
  Eigen::Matrix<T, 6, 1> wrench =
      Eigen::Matrix<T, 6, 1>::Zero();  // [force; moment about the point]
};

}  // namespace detail

/// Scratch space of the assemblies, sized on first use. A body's packed columns are 6-vectors
/// [ṽ of the centre of mass; w̃], read back in their 3-vector halves.
template <typename T>
struct KaneScratch {
  Eigen::Matrix<T, 6, Eigen::Dynamic> jacobian;   // J̃
  Eigen::Matrix<T, 6, Eigen::Dynamic> dependent;  // a body's dependent columns
  std::vector<detail::Composite<T>> composites;   // per body
  std::vector<unsigned char> column_flags;        // of the body being added
  std::vector<int> packed_index;                  // its packed columns' outputs
  std::vector<unsigned char> packed_own;          // and whether each is its own
};

namespace detail {

/// Adds body k's own inertia (about its centre of mass, ground axes) and its applied minus
/// inertial wrench at q̈ = 0 to `out`, on top of extra bias accelerations of the centre of mass
/// and the body (the embedding's γ_d terms). Returns the centre of mass's offset ρ from the
/// body origin.
template <typename T>
Vector3<T> addBodyInertia(const Model& model, std::size_t k, const BodyMotion<T>& b,
                          const BodyLoad<T>& load, const Vector3<T>& extra_accel,
                          const Vector3<T>& extra_alpha, Composite<T>& out) {
  const Body& body = model.bodies()[k];
  const Vector3<T> rho = b.rotation * body.com.template cast<T>();
  const Matrix3<T> inertia = b.rotation * body.inertia.template cast<T>() * b.rotation.transpose();
  const T mass = T(body.mass);
  const Vector3<T> accel =
      b.accel_bias + b.alpha_bias.cross(rho) + b.omega.cross(b.omega.cross(rho)) + extra_accel;
  out.mass += mass;
  out.inertia += inertia;
  out.wrench.template head<3>() += load.force + mass * (model.gravity.template cast<T>() - accel);
  out.wrench.template tail<3>() +=
      load.torque - inertia * (b.alpha_bias + extra_alpha) - b.omega.cross(inertia * b.omega);
  return rho;
}

/// Adds composite `c`, about point A, to `to`, about point B: d = A − B, h_B = h_A + m·d,
/// I_B = I_A + S(d)ᵀS(h_A) + S(h_A)ᵀS(d) + m·S(d)ᵀS(d) with S(x)ᵀS(y) = (x·y)·1 − y·xᵀ, and the
/// moment gains d × F.
template <typename T>
void addShiftedComposite(const Composite<T>& c, const Vector3<T>& d, Composite<T>& to) {
  const Vector3<T>& h = c.first_moment;
  const Matrix3<T> cross_terms =
      T(2.0) * d.dot(h) * Matrix3<T>::Identity() - h * d.transpose() - d * h.transpose();
  to.mass += c.mass;
  to.first_moment += h + c.mass * d;
  to.inertia += c.inertia + cross_terms +
                c.mass * (d.squaredNorm() * Matrix3<T>::Identity() - d * d.transpose());
  to.wrench.template head<3>() += c.wrench.template head<3>();
  to.wrench.template tail<3>() +=
      c.wrench.template tail<3>() + d.cross(Vector3<T>(c.wrench.template head<3>()));
}

/// Column c of a body's [V of its centre of mass; W], with the centre of mass at ρ from the
/// body origin: V_com = V − [ρ]×W.
template <typename T, typename Column>
void packColumn(const BodyMotion<T>& b, const Vector3<T>& rho, int c, Column&& out) {
  const Vector3<T> w = b.W.col(c);
  out.template head<3>() = b.V.col(c) - rho.cross(w);
  out.template tail<3>() = w;
}

/// Adds Σ J̃ᵢᵀ·M·J̃ⱼ and J̃ⱼᵀ·wrench of composite `c` on its packed columns (the first s of
/// scratch.jacobian, output indices `index`, ascending) to the upper triangle of `mass` and
/// to `rhs`, for the entries with at least one own column (`own` per packed column, or null
/// for all): the others are summed in the parent's composite. With `decoupled` (per output
/// index, or empty), the coupling terms of decoupled coordinates are skipped and only their
/// diagonal is kept (Model 3, paper §3).
template <typename T>
void accumulateBody(const Composite<T>& c, Eigen::Index s, const int* index,
                    const unsigned char* own, const std::vector<unsigned char>& decoupled,
                    KaneScratch<T>& scratch, MatrixX<T>& mass, VectorX<T>& rhs) {
  const auto jacobian = scratch.jacobian.leftCols(s);
  // Per packed column: bit 1 own, bit 2 decoupled.
  std::vector<unsigned char>& flags = scratch.column_flags;
  flags.resize(static_cast<std::size_t>(s));
  for (Eigen::Index i = 0; i < s; ++i)
    flags[static_cast<std::size_t>(i)] = static_cast<unsigned char>(
        (!own || own[i] ? 1 : 0) |
        (!decoupled.empty() && decoupled[static_cast<std::size_t>(index[i])] ? 2 : 0));
  for (Eigen::Index j = 0; j < s; ++j) {
    const unsigned char flag_j = flags[static_cast<std::size_t>(j)];
    if (!(flag_j & 1)) continue;
    const int cj = index[j];
    // The column's inertial image M·J̃ⱼ = [m·v − h × w; h × v + I·w], kept in 3-vector
    // halves: a 6-vector written in halves and read at once would stall store forwarding.
    const Vector3<T> v = jacobian.col(j).template head<3>(), w = jacobian.col(j).template tail<3>();
    const Vector3<T> image_v = c.mass * v - c.first_moment.cross(w),
                     image_w = c.first_moment.cross(v) + c.inertia * w;
    auto dotImage = [&](Eigen::Index i) {
      return jacobian.col(i).template head<3>().dot(image_v) +
             jacobian.col(i).template tail<3>().dot(image_w);
    };
    rhs[cj] += v.dot(c.wrench.template head<3>()) + w.dot(c.wrench.template tail<3>());
    if (flag_j & 2) {
      mass(cj, cj) += dotImage(j);
      continue;
    }
    // The upper triangle only (the index is ascending); the caller mirrors it. An own pair
    // is summed once, from its right column.
    for (Eigen::Index i = 0; i < s; ++i) {
      const unsigned char flag_i = flags[static_cast<std::size_t>(i)];
      if ((flag_i & 2) || ((flag_i & 1) && i > j)) continue;
      const T entry = dotImage(i);
      if (i <= j)
        mass(index[i], cj) += entry;
      else
        mass(cj, index[i]) += entry;
    }
  }
}

template <typename T>
void mirrorUpperTriangle(MatrixX<T>& mass) {
  for (Eigen::Index j = 0; j < mass.cols(); ++j)
    for (Eigen::Index i = j + 1; i < mass.rows(); ++i) mass(i, j) = mass(j, i);
}

template <typename T>
void sizeScratch(KaneScratch<T>& scratch, Eigen::Index columns, Eigen::Index dependent,
                 std::size_t bodies) {
  scratch.jacobian.resize(6, columns);
  scratch.dependent.resize(6, dependent);
  scratch.composites.assign(bodies, Composite<T>{});
  scratch.packed_index.resize(static_cast<std::size_t>(columns));
  scratch.packed_own.resize(static_cast<std::size_t>(columns));
}

}  // namespace detail

/// Accumulates a (n × n) and f − b q̇ (n). `loads` has one entry per body (gravity is added
/// here, not in `loads`); `generalized` is added to f as is. Each body contributes on its
/// support columns only (Body::support). Allocates nothing once the outputs and the scratch
/// have their sizes.
template <typename T>
void assembleKane(const Model& model, const std::vector<BodyMotion<T>>& bodies,
                  const std::vector<BodyLoad<T>>& loads, const VectorX<T>& generalized,
                  MatrixX<T>& mass, VectorX<T>& rhs, KaneScratch<T>& scratch) {
  const int n = model.coordinateCount();
  mass.setZero(n, n);
  rhs = generalized;
  detail::sizeScratch(scratch, n, 0, model.bodies().size());
  for (std::size_t k = 0; k < model.bodies().size(); ++k) {
    const std::vector<int>& support = model.bodies()[k].support;
    detail::Composite<T>& body = scratch.composites[k];
    const Vector3<T> rho = detail::addBodyInertia(
        model, k, bodies[k], loads[k], Vector3<T>::Zero().eval(), Vector3<T>::Zero().eval(), body);
    const auto s = static_cast<Eigen::Index>(support.size());
    for (Eigen::Index i = 0; i < s; ++i)
      detail::packColumn(bodies[k], rho, support[static_cast<std::size_t>(i)],
                         scratch.jacobian.col(i));
    detail::accumulateBody(body, s, support.data(), nullptr, {}, scratch, mass, rhs);
  }
  detail::mirrorUpperTriangle(mass);
}

/// The embedded equations directly (docs/dynamics.md, paper eq. 15–18): [A] = B_diᵀ·a·B_di and
/// {R} = B_diᵀ(f − b q̇ − a γ_d), as sums over the bodies of their partial velocities in the
/// independent speeds, Ṽ = V_I − V_D·E, with q̈_D = γ_D − E·q̈_i in their bias accelerations.
/// Bodies carried rigidly on their parent's columns (EmbeddedBodyColumns::folds_into_parent)
/// join the parent's composite for those columns, children first, so each entry is summed
/// once per composite instead of once per body. `e` is E = B_d⁻¹B_i (dependent ×
/// independent), `gamma_dependent` is γ_D = B_d⁻¹γ, both in the orders of `pattern`'s
/// partition. [A] and {R} are in the independent set's order. `decoupled` flags the
/// independent positions whose coupling terms are left out (or is empty). Allocates
/// nothing once the outputs and the scratch have their sizes.
template <typename T>
void assembleEmbeddedKane(const Model& model, const EmbeddingPattern& pattern,
                          const std::vector<int>& independent, const std::vector<int>& dependent,
                          const std::vector<BodyMotion<T>>& bodies,
                          const std::vector<BodyLoad<T>>& loads, const VectorX<T>& generalized,
                          const MatrixX<T>& e, const VectorX<T>& gamma_dependent,
                          const std::vector<unsigned char>& decoupled, MatrixX<T>& mass,
                          VectorX<T>& rhs, KaneScratch<T>& scratch) {
  const auto ni = static_cast<Eigen::Index>(independent.size());
  mass.setZero(ni, ni);
  rhs.resize(ni);
  // B_diᵀ applied to the generalized forces: f_I − Eᵀ f_D.
  for (Eigen::Index j = 0; j < ni; ++j) {
    T value = generalized[independent[static_cast<std::size_t>(j)]];
    for (std::size_t r = 0; r < dependent.size(); ++r)
      value -= e(static_cast<Eigen::Index>(r), j) * generalized[dependent[r]];
    rhs[j] = value;
  }
  detail::sizeScratch(scratch, ni, static_cast<Eigen::Index>(dependent.size()),
                      model.bodies().size());
  for (std::size_t k = model.bodies().size(); k-- > 0;) {
    const EmbeddedBodyColumns& columns = pattern.bodies[k];
    const BodyMotion<T>& b = bodies[k];
    detail::Composite<T>& composite = scratch.composites[k];  // holds the folded children already
    // The dependent columns, and what γ_D adds to the accelerations: J·q̈ = J̃·q̈_i + J_D·γ_D.
    const Vector3<T> rho = b.rotation * model.bodies()[k].com.template cast<T>();
    const auto nd = static_cast<Eigen::Index>(columns.dependent.size());
    // In 3-vector locals: the halves are read as they were written (a 6-vector's middle
    // packet would straddle two stores and stall their forwarding).
    Vector3<T> extra_v = Vector3<T>::Zero(), extra_w = Vector3<T>::Zero();
    for (Eigen::Index t = 0; t < nd; ++t) {
      const int c = columns.dependent[static_cast<std::size_t>(t)];
      const Vector3<T> w = b.W.col(c), v = b.V.col(c) - rho.cross(w);
      scratch.dependent.col(t) << v, w;
      const T rate = gamma_dependent[columns.dependent_row[static_cast<std::size_t>(t)]];
      extra_v += rate * v;
      extra_w += rate * w;
    }
    detail::addBodyInertia(model, k, b, loads[k], extra_v, extra_w, composite);
    // The packed columns: all of them when an own column is coupled (its entries pair with
    // every column), else the own ones alone (a spinning wheel's decoupled spin).
    bool any_own = false, own_coupled = false;
    for (std::size_t i = 0; i < columns.columns.size(); ++i)
      if (columns.own[i]) {
        any_own = true;
        own_coupled = own_coupled || decoupled.empty() ||
                      !decoupled[static_cast<std::size_t>(columns.columns[i])];
      }
    if (any_own) {
      Eigen::Index s = 0;
      for (std::size_t i = 0; i < columns.columns.size(); ++i) {
        if (!own_coupled && !columns.own[i]) continue;
        Vector3<T> v = Vector3<T>::Zero(), w = Vector3<T>::Zero();
        const int source = columns.source[i];
        if (source >= 0) {
          w = b.W.col(source);
          v = b.V.col(source) - rho.cross(w);
        }
        const int position = columns.columns[i];
        for (int c = columns.correction_offset[i]; c < columns.correction_offset[i + 1]; ++c) {
          const auto t =
              static_cast<Eigen::Index>(columns.correction_slot[static_cast<std::size_t>(c)]);
          const T factor = e(columns.dependent_row[static_cast<std::size_t>(t)], position);
          v -= factor * scratch.dependent.col(t).template head<3>();
          w -= factor * scratch.dependent.col(t).template tail<3>();
        }
        scratch.jacobian.col(s) << v, w;
        scratch.packed_index[static_cast<std::size_t>(s)] = position;
        scratch.packed_own[static_cast<std::size_t>(s)] = columns.own[i];
        ++s;
      }
      detail::accumulateBody(composite, s, scratch.packed_index.data(), scratch.packed_own.data(),
                             decoupled, scratch, mass, rhs);
    }
    if (columns.folds_into_parent) {
      const auto parent = static_cast<std::size_t>(model.bodies()[k].joint.parent);
      const BodyMotion<T>& p = bodies[parent];
      const Vector3<T> parent_com =
          p.origin + p.rotation * model.bodies()[parent].com.template cast<T>();
      detail::addShiftedComposite(composite, Vector3<T>(b.origin + rho - parent_com),
                                  scratch.composites[parent]);
    }
  }
  detail::mirrorUpperTriangle(mass);
}

}  // namespace steercal::dynamics

#pragma once
// Tree kinematics in relative coordinates, templated on the scalar type (double for
// simulation, ceres::Jet for derivatives). For every body it computes, in the ground frame,
// the pose, the velocity and, per generalized speed, the partial velocity matrix V_k and
// partial angular velocity matrix W_k of its frame origin (paper eq. 4–9), together with
// the velocity-product ("bias") accelerations — the accelerations the body would have with
// q̈ = 0. Then a_k = V_k q̈ + a_bias and α_k = W_k q̈ + α_bias.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "steercal/common/rotation.hpp"
#include "steercal/dynamics/mbs/driven_joint.hpp"
#include "steercal/dynamics/mbs/model.hpp"

namespace steercal::dynamics {

using steercal::Matrix3;
using steercal::Vector3;
template <typename T>
using VectorX = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <typename T>
using MatrixX = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T>
using Matrix3X = Eigen::Matrix<T, 3, Eigen::Dynamic>;

/// Velocity, partial velocities and bias acceleration of a point fixed in a body.
template <typename T>
struct PointMotion {
  Vector3<T> position, velocity, accel_bias;
  Vector3<T> offset;  // from the body origin, ground axes (zero for a ground point)
  Matrix3X<T> V;
};

template <typename T>
Matrix3<T> skew(const Vector3<T>& v) {
  Matrix3<T> s;
  s << T(0.0), -v.z(), v.y(), v.z(), T(0.0), -v.x(), -v.y(), v.x(), T(0.0);
  return s;
}

/// Relative motion of a joint in its joint frame.
template <typename T>
struct JointMotion {
  Matrix3<T> rotation = Matrix3<T>::Identity();
  Vector3<T> translation = Vector3<T>::Zero();
  Eigen::Matrix<T, 3, 6> H_omega = Eigen::Matrix<T, 3, 6>::Zero();  // ω_rel = H_ω q̇_joint
  Eigen::Matrix<T, 3, 6> H_v = Eigen::Matrix<T, 3, 6>::Zero();      // v_rel = H_v q̇_joint
  Vector3<T> omega = Vector3<T>::Zero(), velocity = Vector3<T>::Zero();
  Vector3<T> alpha_bias = Vector3<T>::Zero(), accel_bias = Vector3<T>::Zero();
};

/// A driven joint's evaluation workspace, kept with its body's motion so that the tree
/// pass writes only into caller-owned data (sized on first use, then reused).
template <typename T>
struct DrivenJointData {
  DrivenJointMotion motion;  // the double evaluation
  Eigen::VectorXd inputs, rates;
  Eigen::VectorXd shifted_inputs, shifted_rates;  // dual numbers: the central differences
  Eigen::MatrixXd J_omega_plus, J_v_plus;
  JointMotion<T> frame, own;  // a driven frame carrying the joint's own coordinates
  Matrix3X<T> J_omega, J_v;   // the driven inputs' Jacobian columns, joint frame
};

template <typename T>
struct BodyMotion {
  Matrix3<T> rotation;                 // body frame → ground
  Vector3<T> origin, velocity, omega;  // of the body frame origin
  Vector3<T> accel_bias, alpha_bias;
  Matrix3X<T> V, W;                           // 3 × n partial (angular) velocities of the origin
  const std::vector<int>* support = nullptr;  // the columns of V and W that can be nonzero
  // Kept from the position pass for the velocity pass: the joint's relative motion, the
  // joint frame's rotation in the ground, and the lever from the parent's origin.
  JointMotion<T> joint;
  Matrix3<T> joint_frame;
  Vector3<T> lever;
  DrivenJointData<T> driven;  // driven joints only
};

/// The rates of a Cardan joint whose axes are columns `column`..`column + 2` of H_ω (ax, ay,
/// az, as cardanMotion sets them): ω_rel, and the bias of the relative angular
/// acceleration. d/dt of the moving axes: ȧy = (az ψ̇) × ay, ȧx = (az ψ̇ + ay β̇) × ax.
template <typename T>
void cardanRates(const T* qd, int column, JointMotion<T>& m) {
  const Vector3<T> ax = m.H_omega.col(column), ay = m.H_omega.col(column + 1),
                   az = m.H_omega.col(column + 2);
  m.omega = ax * qd[0] + ay * qd[1] + az * qd[2];
  const Vector3<T> w_z = az * qd[2];
  m.alpha_bias = w_z.cross(ay) * qd[1] + (w_z + ay * qd[1]).cross(ax) * qd[0];
}

/// Rz(ψ)·Ry(β)·Rx(α) with angles (α, β, ψ) = q[0..2]: the rotation and the columns of H_ω at
/// `column`.
template <typename T>
void cardanMotion(const T* q, int column, JointMotion<T>& m) {
  const Matrix3<T> rz = rotationZ(q[2]);
  const Matrix3<T> rzy = rz * rotationY(q[1]);
  m.rotation = rzy * rotationX(q[0]);
  m.H_omega.col(column) = rzy.col(0);
  m.H_omega.col(column + 1) = rz.col(1);
  m.H_omega.col(column + 2) = Vector3<T>::UnitZ();
}

/// A joint's own rates from its Jacobian columns (already in m) at its speeds qd: ω_rel,
/// v_rel and their bias accelerations, joint frame. Driven joints are not handled here.
template <typename T>
void jointRates(JointType type, const T* qd, JointMotion<T>& m) {
  m.omega.setZero();
  m.velocity.setZero();
  m.alpha_bias.setZero();
  m.accel_bias.setZero();
  switch (type) {
    case JointType::Revolute:
      m.omega = m.H_omega.col(0) * qd[0];
      break;
    case JointType::Prismatic:
      m.velocity = m.H_v.col(0) * qd[0];
      break;
    case JointType::Spherical:
      cardanRates(qd, 0, m);
      break;
    case JointType::Free:
      m.velocity << qd[0], qd[1], qd[2];
      cardanRates(qd + 3, 3, m);
      break;
    case JointType::Driven:
      break;
  }
}

/// A joint's relative motion at its coordinates q and speeds qd, into `m`: every part the
/// kinematics reads is written (the first jointCoordinateCount columns of H_ω and H_v), so
/// `m` can be reused from one evaluation to the next without clearing.
template <typename T>
void jointMotion(const Joint& joint, const T* q, const T* qd, JointMotion<T>& m) {
  switch (joint.type) {
    case JointType::Revolute:
      m.rotation = axisAngleRotation(joint.axis, q[0]);
      m.translation.setZero();
      m.H_omega.col(0) = joint.axis.template cast<T>();
      m.H_v.col(0).setZero();
      break;
    case JointType::Prismatic:
      m.rotation.setIdentity();
      m.translation = joint.axis.template cast<T>() * q[0];
      m.H_omega.col(0).setZero();
      m.H_v.col(0) = joint.axis.template cast<T>();
      break;
    case JointType::Spherical:
      m.translation.setZero();
      m.H_v.template leftCols<3>().setZero();
      cardanMotion(q, 0, m);
      break;
    case JointType::Driven:  // see drivenJointMotion
      m.rotation.setIdentity();
      m.translation.setZero();
      break;
    case JointType::Free:
      m.translation << q[0], q[1], q[2];
      m.H_v.template leftCols<3>().setIdentity();
      m.H_v.template rightCols<3>().setZero();
      m.H_omega.template leftCols<3>().setZero();
      cardanMotion(q + 3, 3, m);
      break;
  }
  jointRates(joint.type, qd, m);
}

template <typename T>
JointMotion<T> jointMotion(const Joint& joint, const T* q, const T* qd) {
  JointMotion<T> m;
  jointMotion(joint, q, qd, m);
  return m;
}

/// A driven joint's motion in double at input values and rates, with its Jacobian columns.
inline void drivenJointMotionAt(const Joint& joint, const double* inputs, const double* rates,
                                ValueView u, DrivenJointMotion& d, JointMotion<double>& m) {
  joint.driven->evaluate(inputs, rates, u, d);
  m.rotation = d.rotation;
  m.translation = d.translation;
  m.omega = d.J_omega * Eigen::Map<const Eigen::VectorXd>(rates, d.J_omega.cols());
  m.velocity = d.J_v * Eigen::Map<const Eigen::VectorXd>(rates, d.J_v.cols());
  m.alpha_bias = d.alpha_bias;
  m.accel_bias = d.accel_bias;
}

/// The relative motion of a driven joint, with its Jacobian columns at its inputs. The
/// motion is evaluated in double (DrivenMotion's interface). For dual numbers, the value
/// parts come from that evaluation and each derivative part is a central difference of it
/// along the inputs' derivative direction: accurate to about 1e-9 relative, not exact,
/// because exact ones would need second-order dual numbers, which Ceres' Jet cannot nest
/// inside Eigen expressions.
template <typename T>
void drivenJointMotion(const Joint& joint, const VectorX<T>& q, const VectorX<T>& qd, ValueView u,
                       DrivenJointData<T>& w, JointMotion<T>& m) {
  const auto count = static_cast<Eigen::Index>(joint.driven_inputs.size());
  DrivenJointMotion& d = w.motion;
  Eigen::VectorXd &inputs = w.inputs, &rates = w.rates;
  Matrix3X<T>&J_omega = w.J_omega, &J_v = w.J_v;
  inputs.resize(count);
  rates.resize(count);
  for (Eigen::Index k = 0; k < count; ++k) {
    inputs[k] = scalarValue(q[joint.driven_inputs[static_cast<std::size_t>(k)]]);
    rates[k] = scalarValue(qd[joint.driven_inputs[static_cast<std::size_t>(k)]]);
  }
  if constexpr (std::is_same_v<T, double>) {
    drivenJointMotionAt(joint, inputs.data(), rates.data(), u, d, m);
    J_omega = d.J_omega;
    J_v = d.J_v;
  } else {
    JointMotion<double> centre;
    drivenJointMotionAt(joint, inputs.data(), rates.data(), u, d, centre);
    J_omega.resize(3, count);
    J_v.resize(3, count);
    auto setValues = [](auto& jet_matrix, const auto& values) {
      for (Eigen::Index i = 0; i < values.rows(); ++i)
        for (Eigen::Index j = 0; j < values.cols(); ++j) jet_matrix(i, j) = T(values(i, j));
    };
    setValues(m.rotation, centre.rotation);
    setValues(m.translation, centre.translation);
    setValues(m.omega, centre.omega);
    setValues(m.velocity, centre.velocity);
    setValues(m.alpha_bias, centre.alpha_bias);
    setValues(m.accel_bias, centre.accel_bias);
    setValues(J_omega, d.J_omega);
    setValues(J_v, d.J_v);
    Eigen::VectorXd &shifted_inputs = w.shifted_inputs, &shifted_rates = w.shifted_rates;
    Eigen::MatrixXd &J_omega_plus = w.J_omega_plus, &J_v_plus = w.J_v_plus;
    constexpr double h = 1e-6;
    constexpr int dimension = decltype(T::v)::RowsAtCompileTime;
    for (int p = 0; p < dimension; ++p) {
      JointMotion<double> side[2];
      for (int s = 0; s < 2; ++s) {
        const double sign = s == 0 ? 1.0 : -1.0;
        shifted_inputs = inputs;
        shifted_rates = rates;
        for (Eigen::Index k = 0; k < count; ++k) {
          const int index = joint.driven_inputs[static_cast<std::size_t>(k)];
          shifted_inputs[k] += sign * h * scalarValue(q[index].v[p]);
          shifted_rates[k] += sign * h * scalarValue(qd[index].v[p]);
        }
        drivenJointMotionAt(joint, shifted_inputs.data(), shifted_rates.data(), u, d, side[s]);
        if (s == 0) {
          J_omega_plus = d.J_omega;
          J_v_plus = d.J_v;
        }
      }
      auto setDerivative = [p](auto& jet_matrix, const auto& plus, const auto& minus) {
        for (Eigen::Index i = 0; i < plus.rows(); ++i)
          for (Eigen::Index j = 0; j < plus.cols(); ++j)
            jet_matrix(i, j).v[p] = (plus(i, j) - minus(i, j)) / (2.0 * h);
      };
      setDerivative(m.rotation, side[0].rotation, side[1].rotation);
      setDerivative(m.translation, side[0].translation, side[1].translation);
      setDerivative(m.omega, side[0].omega, side[1].omega);
      setDerivative(m.velocity, side[0].velocity, side[1].velocity);
      setDerivative(m.alpha_bias, side[0].alpha_bias, side[1].alpha_bias);
      setDerivative(m.accel_bias, side[0].accel_bias, side[1].accel_bias);
      setDerivative(J_omega, J_omega_plus, d.J_omega);
      setDerivative(J_v, J_v_plus, d.J_v);
    }
  }
}

/// The joint's own motion `own` (with `own_count` coordinates) carried by a driven frame
/// `frame` (both relative to the joint frame), into `m`: the composed relative motion, with
/// the own coordinates' columns rotated into the joint frame and the driven inputs'
/// translational columns given the lever of the own translation.
template <typename T>
void composeJointMotion(const JointMotion<T>& frame, const JointMotion<T>& own, int own_count,
                        const Eigen::Matrix<T, 3, Eigen::Dynamic>& driven_omega,
                        Eigen::Matrix<T, 3, Eigen::Dynamic>& driven_v, JointMotion<T>& m) {
  const Matrix3<T>& r = frame.rotation;
  const Vector3<T> lever = r * own.translation;
  const Vector3<T> omega_own = r * own.omega, v_own = r * own.velocity;
  m.rotation = r * own.rotation;
  m.translation = frame.translation + lever;
  m.omega = frame.omega + omega_own;
  m.velocity = frame.velocity + frame.omega.cross(lever) + v_own;
  m.alpha_bias = frame.alpha_bias + frame.omega.cross(omega_own) + r * own.alpha_bias;
  m.accel_bias = frame.accel_bias + frame.alpha_bias.cross(lever) +
                 frame.omega.cross(frame.omega.cross(lever)) + T(2.0) * frame.omega.cross(v_own) +
                 r * own.accel_bias;
  m.H_omega.leftCols(own_count).noalias() = r * own.H_omega.leftCols(own_count);
  m.H_v.leftCols(own_count).noalias() = r * own.H_v.leftCols(own_count);
  driven_v.noalias() -= skew(lever) * driven_omega;
}

/// A driven joint's relative motion (with its own coordinates' motion composed on, if any)
/// into `m`, and its inputs' Jacobian columns into w.J_omega and w.J_v.
template <typename T>
void drivenBodyMotion(const Body& body, const VectorX<T>& q, const VectorX<T>& qd, ValueView u,
                      DrivenJointData<T>& w, JointMotion<T>& m) {
  const Joint& joint = body.joint;
  const int c0 = body.first_coordinate, own_count = jointCoordinateCount(joint.type);
  if (own_count == 0) {
    drivenJointMotion(joint, q, qd, u, w, m);
    return;
  }
  // A driven frame carrying the joint's own motion (Model 4's front wheel: steered and
  // cambered by functions, spinning on its own coordinate).
  drivenJointMotion(joint, q, qd, u, w, w.frame);
  jointMotion(joint, q.data() + c0, qd.data() + c0, w.own);
  composeJointMotion(w.frame, w.own, own_count, w.J_omega, w.J_v, m);
}

/// The velocity and bias accelerations of a body from its parent's (none for the ground)
/// and its joint's rates, with the joint frame and lever of the position pass.
template <typename T>
void propagateVelocities(const BodyMotion<T>* parent, BodyMotion<T>& out) {
  const JointMotion<T>& m = out.joint;
  const Matrix3<T>& rpj = out.joint_frame;
  const Vector3<T> omega_rel = rpj * m.omega, v_rel = rpj * m.velocity;
  if (!parent) {
    out.omega = omega_rel;
    out.velocity = v_rel;
    out.alpha_bias = rpj * m.alpha_bias;
    out.accel_bias = rpj * m.accel_bias;
    return;
  }
  const BodyMotion<T>& p = *parent;
  const Vector3<T>& d = out.lever;
  out.omega = p.omega + omega_rel;
  out.velocity = p.velocity + p.omega.cross(d) + v_rel;
  out.alpha_bias = p.alpha_bias + p.omega.cross(omega_rel) + rpj * m.alpha_bias;
  out.accel_bias = p.accel_bias + p.alpha_bias.cross(d) + p.omega.cross(p.omega.cross(d)) +
                   T(2.0) * p.omega.cross(v_rel) + rpj * m.accel_bias;
}

/// Body k's motion at (q, q̇) and exogenous inputs u (read by driven joints only), from its
/// parent's (which must be up to date). `bodies` must have one entry per body; its matrices
/// are resized on first use only.
template <typename T>
void updateBodyMotion(const Model& model, std::size_t k, const VectorX<T>& q, const VectorX<T>& qd,
                      std::vector<BodyMotion<T>>& bodies, ValueView u = {}) {
  const int n = model.coordinateCount();
  const Body& body = model.bodies()[k];
  const Joint& joint = body.joint;
  BodyMotion<T>& out = bodies[k];
  // Only the support columns are ever written, so the others stay zero from the first pass.
  if (out.support != &body.support || out.V.cols() != n) {
    out.V.setZero(3, n);
    out.W.setZero(3, n);
    out.support = &body.support;
  }
  const int c0 = body.first_coordinate, nc = jointCoordinateCount(joint.type);
  const bool driven = joint.driven != nullptr;
  const Matrix3X<T>&driven_omega = out.driven.J_omega, &driven_v = out.driven.J_v;
  if (driven)
    drivenBodyMotion(body, q, qd, u, out.driven, out.joint);
  else
    jointMotion(joint, q.data() + c0, qd.data() + c0, out.joint);
  const JointMotion<T>& m = out.joint;
  const BodyMotion<T>* p =
      joint.parent == kGround ? nullptr : &bodies[static_cast<std::size_t>(joint.parent)];
  const Matrix3<T> joint_rotation = joint.rotation.template cast<T>();
  out.joint_frame = p ? Matrix3<T>(p->rotation * joint_rotation) : joint_rotation;
  const Matrix3<T>& rpj = out.joint_frame;
  out.lever = (p ? Vector3<T>(p->rotation * joint.origin.template cast<T>())
                 : Vector3<T>(joint.origin.template cast<T>())) +
              rpj * m.translation;
  out.rotation = rpj * m.rotation;
  out.origin = p ? Vector3<T>(p->origin + out.lever) : out.lever;
  propagateVelocities(p, out);
  // The parent's columns carried over, each with the lever d: V_c = V_p − [d]× W_p; then
  // the joint's own columns and a driven joint's inputs'.
  if (p)
    for (int c : *p->support) {
      out.W.col(c) = p->W.col(c);
      out.V.col(c) = p->V.col(c) - out.lever.cross(Vector3<T>(p->W.col(c)));
    }
  if (nc > 0) {
    out.W.middleCols(c0, nc).noalias() = rpj * m.H_omega.leftCols(nc);
    out.V.middleCols(c0, nc).noalias() = rpj * m.H_v.leftCols(nc);
  }
  if (driven)
    for (std::size_t input = 0; input < joint.driven_inputs.size(); ++input) {
      // On top of the parent's column, or alone where the parent has none.
      const int c = joint.driven_inputs[input];
      if (!p || !std::binary_search(p->support->begin(), p->support->end(), c)) {
        out.W.col(c).setZero();
        out.V.col(c).setZero();
      }
      out.W.col(c) += rpj * driven_omega.col(static_cast<Eigen::Index>(input));
      out.V.col(c) += rpj * driven_v.col(static_cast<Eigen::Index>(input));
    }
}

/// All bodies' motion at (q, q̇) and inputs u.
template <typename T>
void updateBodyMotion(const Model& model, const VectorX<T>& q, const VectorX<T>& qd,
                      std::vector<BodyMotion<T>>& bodies, ValueView u = {}) {
  for (std::size_t k = 0; k < model.bodies().size(); ++k)
    updateBodyMotion(model, k, q, qd, bodies, u);
}

/// The velocity pass alone for body k: its velocities and bias accelerations at new speeds
/// q̇, with the pose and partial velocities of its last updateBodyMotion at the same q, and
/// its parent's velocities (which must be up to date).
template <typename T>
void updateBodyVelocities(const Model& model, std::size_t k, const VectorX<T>& q,
                          const VectorX<T>& qd, std::vector<BodyMotion<T>>& bodies,
                          ValueView u = {}) {
  const Body& body = model.bodies()[k];
  BodyMotion<T>& out = bodies[k];
  if (body.joint.driven) {
    drivenBodyMotion(body, q, qd, u, out.driven, out.joint);
  } else {
    jointRates(body.joint.type, qd.data() + body.first_coordinate, out.joint);
  }
  propagateVelocities(
      body.joint.parent == kGround ? nullptr : &bodies[static_cast<std::size_t>(body.joint.parent)],
      out);
}

/// The velocity pass of every body.
template <typename T>
void updateBodyVelocities(const Model& model, const VectorX<T>& q, const VectorX<T>& qd,
                          std::vector<BodyMotion<T>>& bodies, ValueView u = {}) {
  for (std::size_t k = 0; k < model.bodies().size(); ++k)
    updateBodyVelocities(model, k, q, qd, bodies, u);
}

/// The motion of a point fixed in a body (or in the ground), into `out`, which allocates
/// only the first time. Without `partials`, V is left as it was.
template <typename T>
void pointMotion(const std::vector<BodyMotion<T>>& bodies, const BodyPoint& point, int n,
                 PointMotion<T>& out, bool partials = true) {
  if (point.body == kGround) {
    out.position = point.point.template cast<T>();
    out.offset.setZero();
    out.velocity.setZero();
    out.accel_bias.setZero();
    if (partials) out.V.setZero(3, n);
    return;
  }
  const BodyMotion<T>& b = bodies[static_cast<std::size_t>(point.body)];
  const Vector3<T> rho = b.rotation * point.point.template cast<T>();
  out.offset = rho;
  out.position = b.origin + rho;
  out.velocity = b.velocity + b.omega.cross(rho);
  out.accel_bias = b.accel_bias + b.alpha_bias.cross(rho) + b.omega.cross(b.omega.cross(rho));
  if (!partials) return;
  out.V.setZero(3, n);
  for (int c : *b.support) out.V.col(c) = b.V.col(c) - rho.cross(Vector3<T>(b.W.col(c)));
}

template <typename T>
PointMotion<T> pointMotion(const std::vector<BodyMotion<T>>& bodies, const BodyPoint& point,
                           int n) {
  PointMotion<T> out;
  pointMotion(bodies, point, n, out);
  return out;
}

}  // namespace steercal::dynamics

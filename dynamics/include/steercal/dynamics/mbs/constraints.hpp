#pragma once
// Constraint equations Φ(q, t) = 0 (paper §2), their Jacobian B = Φ_q, the velocity
// right-hand side g = −Φ_t (B q̇ = g) and the acceleration right-hand side γ (B q̈ = γ),
// all from the partial velocities and bias accelerations of the points involved.

#include "steercal/dynamics/mbs/kinematics.hpp"

namespace steercal::dynamics {

template <typename T>
struct ConstraintValues {
  VectorX<T> phi, g, gamma;
  MatrixX<T> B;
};

template <typename T>
void evaluateConstraints(const Model& model, const std::vector<BodyMotion<T>>& bodies, const VectorX<T>& q,
                         double time, ConstraintValues<T>& out) {
  const int n = model.coordinateCount(), m = model.constraintEquationCount();
  out.phi.setZero(m);
  out.g.setZero(m);
  out.gamma.setZero(m);
  out.B.setZero(m, n);
  int row = 0;
  for (const Constraint& c : model.constraints()) {
    switch (c.type) {
      case ConstraintType::Spherical: {
        const PointMotion<T> a = pointMotion(bodies, c.a, n), b = pointMotion(bodies, c.b, n);
        out.phi.template segment<3>(row) = a.position - b.position;
        out.B.middleRows(row, 3) = a.V - b.V;
        out.gamma.template segment<3>(row) = b.accel_bias - a.accel_bias;
        break;
      }
      case ConstraintType::Distance: {
        const PointMotion<T> a = pointMotion(bodies, c.a, n), b = pointMotion(bodies, c.b, n);
        const Vector3<T> d = a.position - b.position, dd = a.velocity - b.velocity;
        const T length = T(c.length);
        out.phi[row] = (d.squaredNorm() - length * length) / (T(2.0) * length);
        out.B.row(row) = d.transpose() * (a.V - b.V) / length;
        out.gamma[row] = -(dd.squaredNorm() + d.dot(a.accel_bias - b.accel_bias)) / length;
        break;
      }
      case ConstraintType::RevoluteSpherical: {
        // e = p_b − c with c = p_a on body a and u = R_a·axis; s = u·e is the axial offset,
        // and e·e − s² the squared radius.
        const PointMotion<T> centre = pointMotion(bodies, c.a, n), b = pointMotion(bodies, c.b, n);
        const BodyMotion<T>* body_a = c.a.body == kGround ? nullptr : &bodies[static_cast<std::size_t>(c.a.body)];
        const Vector3<T> u = body_a ? Vector3<T>(body_a->rotation * c.axis.template cast<T>()) : Vector3<T>(c.axis.template cast<T>());
        const Vector3<T> omega = body_a ? body_a->omega : Vector3<T>::Zero();
        const Vector3<T> alpha = body_a ? body_a->alpha_bias : Vector3<T>::Zero();
        const Vector3<T> e = b.position - centre.position, de = b.velocity - centre.velocity;
        const Vector3<T> du = omega.cross(u), ddu = alpha.cross(u) + omega.cross(du);
        const Vector3<T> dde = b.accel_bias - centre.accel_bias;
        const T s = u.dot(e), ds = du.dot(e) + u.dot(de);
        const T dds = ddu.dot(e) + T(2.0) * du.dot(de) + u.dot(dde);
        Eigen::Matrix<T, 1, Eigen::Dynamic> ds_dq = u.transpose() * (b.V - centre.V);
        if (body_a) ds_dq += u.cross(e).transpose() * body_a->W;
        const T radius = T(c.length);
        out.phi[row] = s - T(c.offset);
        out.B.row(row) = ds_dq;
        out.gamma[row] = -dds;
        out.phi[row + 1] = (e.squaredNorm() - s * s - radius * radius) / (T(2.0) * radius);
        out.B.row(row + 1) = (e.transpose() * (b.V - centre.V) - s * ds_dq) / radius;
        out.gamma[row + 1] = -(de.squaredNorm() + e.dot(dde) - ds * ds - s * dds) / radius;
        break;
      }
      case ConstraintType::Gear:
        out.phi[row] = q[c.coordinate] - T(c.ratio) * q[c.other];
        out.B(row, c.coordinate) = T(1.0);
        out.B(row, c.other) = T(-c.ratio);
        break;
      case ConstraintType::Driving: {
        double f = 0.0, df = 0.0, ddf = 0.0;
        c.motion(time, f, df, ddf);
        out.phi[row] = q[c.coordinate] - T(f);
        out.B(row, c.coordinate) = T(1.0);
        out.g[row] = T(df);
        out.gamma[row] = T(ddf);
        break;
      }
    }
    row += c.equationCount();
  }
}

}  // namespace steercal::dynamics

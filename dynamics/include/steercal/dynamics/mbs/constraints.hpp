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
  // Scratch, sized on first use.
  PointMotion<T> a, b;
  Matrix3X<T> relative;                       // V_a − V_b
  Eigen::Matrix<T, 1, Eigen::Dynamic> row;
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
        PointMotion<T>& a = out.a;
        PointMotion<T>& b = out.b;
        pointMotion(bodies, c.a, n, a);
        pointMotion(bodies, c.b, n, b);
        out.phi.template segment<3>(row) = a.position - b.position;
        out.B.middleRows(row, 3) = a.V - b.V;
        out.gamma.template segment<3>(row) = b.accel_bias - a.accel_bias;
        break;
      }
      case ConstraintType::Distance: {
        PointMotion<T>& a = out.a;
        PointMotion<T>& b = out.b;
        pointMotion(bodies, c.a, n, a);
        pointMotion(bodies, c.b, n, b);
        const Vector3<T> d = a.position - b.position, dd = a.velocity - b.velocity;
        const T length = T(c.length);
        out.phi[row] = (d.squaredNorm() - length * length) / (T(2.0) * length);
        out.relative = a.V - b.V;
        out.B.row(row).noalias() = (d / length).transpose() * out.relative;
        out.gamma[row] = -(dd.squaredNorm() + d.dot(a.accel_bias - b.accel_bias)) / length;
        break;
      }
      case ConstraintType::RevoluteSpherical: {
        // e = p_b − c with c = p_a on body a and u = R_a·axis; s = u·e is the axial offset,
        // and e·e − s² the squared radius.
        PointMotion<T>& centre = out.a;
        PointMotion<T>& b = out.b;
        pointMotion(bodies, c.a, n, centre);
        pointMotion(bodies, c.b, n, b);
        const BodyMotion<T>* body_a = c.a.body == kGround ? nullptr : &bodies[static_cast<std::size_t>(c.a.body)];
        const Vector3<T> u = body_a ? Vector3<T>(body_a->rotation * c.axis.template cast<T>()) : Vector3<T>(c.axis.template cast<T>());
        const Vector3<T> omega = body_a ? body_a->omega : Vector3<T>::Zero();
        const Vector3<T> alpha = body_a ? body_a->alpha_bias : Vector3<T>::Zero();
        const Vector3<T> e = b.position - centre.position, de = b.velocity - centre.velocity;
        const Vector3<T> du = omega.cross(u), ddu = alpha.cross(u) + omega.cross(du);
        const Vector3<T> dde = b.accel_bias - centre.accel_bias;
        const T s = u.dot(e), ds = du.dot(e) + u.dot(de);
        const T dds = ddu.dot(e) + T(2.0) * du.dot(de) + u.dot(dde);
        out.relative = b.V - centre.V;
        Eigen::Matrix<T, 1, Eigen::Dynamic>& ds_dq = out.row;
        ds_dq.noalias() = u.transpose() * out.relative;
        if (body_a) ds_dq.noalias() += u.cross(e).transpose() * body_a->W;
        const T radius = T(c.length);
        out.phi[row] = s - T(c.offset);
        out.B.row(row) = ds_dq;
        out.gamma[row] = -dds;
        out.phi[row + 1] = (e.squaredNorm() - s * s - radius * radius) / (T(2.0) * radius);
        out.B.row(row + 1).noalias() = (e / radius).transpose() * out.relative;
        out.B.row(row + 1) -= (s / radius) * ds_dq;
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

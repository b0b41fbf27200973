#pragma once
// The closed-loop kinematics of one Model 1 front corner, templated on the scalar type.
// Coordinates and frames are defined in corner_geometry.hpp.
//
// Loop-closure equations (docs/vehicle-models.md, Model 1 constraints, one corner):
//   upper ball joint, 3 eqs:  P_L + R_K·(UCA_U − LCA_U) − [UCA_B + R_U(θ_U)·(UCA_U − UCA_B)] = 0
//   tie rod, 1 eq:            (|T_U − T_C(r)|² − L²) / (2L) = 0   (≈ length error in metres)
// with P_L the LCA ball joint, R_K the knuckle rotation, T_U = P_L + R_K·(TIEROD_U − LCA_U)
// and T_C(r) = TIEROD_C + (0, r, 0). The unknowns are x = (θ_U, α, β, ψ).

#include <Eigen/Core>
#include <cmath>

#include "steercal/common/rotation.hpp"
#include "steercal/kinematics/corner_geometry.hpp"

namespace steercal {

template <typename T>
using LoopVector = Eigen::Matrix<T, 4, 1>;

/// The loop unknowns x = (θ_U, α, β, ψ) and the input-driven LCA angle θ_L.
template <typename T>
struct CornerCoordinates {
  T lca_angle{};
  LoopVector<T> loop = LoopVector<T>::Zero();  // θ_U, α, β, ψ
};

/// θ_L from the wheel height z, in closed form: ρ cos(θ − θ0) = ρ cos θ0 + z, on the branch
/// through θ = 0. Returns false when z is beyond what the arm can reach at any angle.
template <typename T>
bool lcaAngleFromHeight(const CornerGeometry& g, const T& height, T& lca_angle) {
  using std::acos;
  const double rho = g.lca_height_amplitude;
  const double theta0 = g.lca_height_phase;
  const T cosine = (g.lca_height_offset + height) / rho;
  if (!(std::abs(scalarValue(cosine)) < 1.0)) return false;
  lca_angle = T(theta0) - (theta0 >= 0.0 ? 1.0 : -1.0) * acos(cosine);
  return true;
}

/// Positions of the parts that follow from the coordinates.
template <typename T>
struct KnuckleFrame {
  Matrix3<T> lca_rotation;      // R_L
  Matrix3<T> knuckle_rotation;  // R_K
  Vector3<T> lca_ball;          // P_L
  // World-frame axes of the three knuckle angles, for the Jacobian: ∂(R_K v)/∂q = ω_q × R_K v.
  Vector3<T> axis_alpha, axis_beta, axis_psi;
};

template <typename T>
KnuckleFrame<T> knuckleFrame(const CornerGeometry& g, const T& lca_angle, const LoopVector<T>& x) {
  KnuckleFrame<T> f;
  f.lca_rotation = axisAngleRotation(g.lca_axis, lca_angle);
  f.lca_ball = toScalar<T>(g.lca_pivot) + f.lca_rotation * toScalar<T>(g.lca_ball - g.lca_pivot);
  const Matrix3<T> rz = rotationZ(x[3]);
  const Matrix3<T> rzy = rz * rotationY(x[2]);
  f.knuckle_rotation = f.lca_rotation * rzy * rotationX(x[1]);
  f.axis_psi = f.lca_rotation.col(2);
  f.axis_beta = f.lca_rotation * rz.col(1);
  f.axis_alpha = f.lca_rotation * rzy.col(0);
  return f;
}

/// A knuckle-fixed point, given at its design position, at the current pose.
template <typename T>
Vector3<T> knucklePoint(const CornerGeometry& g, const KnuckleFrame<T>& f, const Vec3& design) {
  return f.lca_ball + f.knuckle_rotation * toScalar<T>(design - g.lca_ball);
}

/// UCA_U carried by the upper arm at angle θ_U.
template <typename T>
Vector3<T> upperArmBall(const CornerGeometry& g, const T& uca_angle) {
  return toScalar<T>(g.uca_pivot) +
         axisAngleRotation(g.uca_axis, uca_angle) * toScalar<T>(g.uca_ball - g.uca_pivot);
}

template <typename T>
Vector3<T> rackPoint(const CornerGeometry& g, const T& rack) {
  Vector3<T> p = toScalar<T>(g.tierod_inner);
  p.y() += rack;
  return p;
}

/// The four loop-closure residuals at a known knuckle frame; their units are metres.
template <typename T>
LoopVector<T> loopResidual(const CornerGeometry& g, const KnuckleFrame<T>& f, const T& rack,
                           const LoopVector<T>& x) {
  const Vector3<T> ball_gap = knucklePoint(g, f, g.uca_ball) - upperArmBall(g, x[0]);
  const Vector3<T> tie_rod = knucklePoint(g, f, g.tierod_outer) - rackPoint(g, rack);
  const double length = g.tie_rod_length;
  LoopVector<T> phi;
  phi << ball_gap, (tie_rod.squaredNorm() - T(length * length)) / (2.0 * length);
  return phi;
}

template <typename T>
LoopVector<T> loopResidual(const CornerGeometry& g, const T& lca_angle, const T& rack,
                           const LoopVector<T>& x) {
  return loopResidual(g, knuckleFrame(g, lca_angle, x), rack, x);
}

/// ∂Φ/∂x, analytic: rotating a point p about an axis ω through a pivot moves it by ω × (p − pivot).
inline Eigen::Matrix4d loopJacobian(const CornerGeometry& g, const KnuckleFrame<double>& f,
                                    double rack, const Eigen::Vector4d& x) {
  const Vec3 upper_arm = upperArmBall(g, x[0]) - g.uca_pivot;
  const Vec3 upper_lever = f.knuckle_rotation * (g.uca_ball - g.lca_ball);
  const Vec3 tierod_lever = f.knuckle_rotation * (g.tierod_outer - g.lca_ball);
  const Vec3 tie_rod_dir = (f.lca_ball + tierod_lever - rackPoint(g, rack)) / g.tie_rod_length;
  Eigen::Matrix4d j;
  j.block<3, 1>(0, 0) = -g.uca_axis.cross(upper_arm);
  j(3, 0) = 0.0;
  const Vec3* axes[3] = {&f.axis_alpha, &f.axis_beta, &f.axis_psi};
  for (int k = 0; k < 3; ++k) {
    j.block<3, 1>(0, k + 1) = axes[k]->cross(upper_lever);
    j(3, k + 1) = tie_rod_dir.dot(axes[k]->cross(tierod_lever));
  }
  return j;
}

inline Eigen::Matrix4d loopJacobian(const CornerGeometry& g, double lca_angle, double rack,
                                    const Eigen::Vector4d& x) {
  return loopJacobian(g, knuckleFrame(g, lca_angle, x), rack, x);
}

/// Assembly-branch indicators of the two loops. Each is the derivative of its loop's
/// squared closing distance with respect to the loop's free rotation; it changes sign only
/// where the loop passes a dead point, so a sign change means the branch has flipped.
struct BranchIndicators {
  double upper = 0.0;   // UCA circle against the knuckle's ball-to-ball distance
  double tierod = 0.0;  // steering-arm circle about the kingpin against the tie-rod length
};

inline BranchIndicators branchIndicators(const CornerGeometry& g, double lca_angle, double rack,
                                         const Eigen::Vector4d& x) {
  const KnuckleFrame<double> f = knuckleFrame(g, lca_angle, x);
  const Vec3 upper_ball = upperArmBall(g, x[0]);
  const Vec3 kingpin = (upper_ball - f.lca_ball).normalized();
  const Vec3 tierod_outer = knucklePoint(g, f, g.tierod_outer);
  BranchIndicators b;
  b.upper = (upper_ball - f.lca_ball).dot(g.uca_axis.cross(upper_ball - g.uca_pivot));
  b.tierod = (tierod_outer - rackPoint(g, rack)).dot(kingpin.cross(tierod_outer - f.lca_ball));
  return b;
}

}  // namespace steercal

#pragma once
// Function-driven joints: the child's rotation and translation relative to its joint frame
// are given, differentiable functions of other coordinates (docs/vehicle-models.md, Model 4: the
// front wheel carrier's orientation from the fitted δ(z, r, φ) and γ(z, r, φ)). The joint has no
// coordinates of its own; its partial velocities are the function's derivatives.
//
// DrivenMotion is the interface the kinematics calls; AutoDiffDrivenMotion implements it for
// any functor templated on the scalar type: exact first derivatives by dual numbers, and
// the velocity-product terms by a central difference of those. The interface is in double;
// kinematics.hpp differentiates it for dual-number scalars.

#include <ceres/jet.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "steercal/dynamics/mbs/evaluation_inputs.hpp"
#include "steercal/dynamics/mbs/model.hpp"

namespace steercal::dynamics {

struct DrivenJointMotion {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_omega, J_v;      // per input rate, joint frame
  Vec3 alpha_bias = Vec3::Zero(), accel_bias = Vec3::Zero();  // at zero input accelerations
};

class DrivenMotion {
 public:
  virtual ~DrivenMotion() = default;
  virtual int inputCount() const = 0;
  /// At input values `q` and rates `qd` (inputCount() each), with the evaluation's
  /// exogenous inputs `u` (evaluation_inputs.hpp), which most motions ignore.
  virtual void evaluate(const double* q, const double* qd, ValueView u,
                        DrivenJointMotion& out) const = 0;
};

/// Functor: template <typename T> void operator()(const T* inputs, Eigen::Matrix<T,3,3>& R,
/// Eigen::Matrix<T,3,1>& t) const, for K inputs.
template <typename Functor, int K>
class AutoDiffDrivenMotion final : public DrivenMotion {
 public:
  explicit AutoDiffDrivenMotion(Functor f) : f_(std::move(f)) {}
  int inputCount() const override { return K; }

  void evaluate(const double* q, const double* qd, ValueView /*u*/,
                DrivenJointMotion& out) const override {
    // Fixed-size storage throughout: evaluation allocates nothing once `out` has its size.
    Jacobians centre, plus, minus;
    firstDerivatives(q, centre);
    // Bias accelerations at q̈ = 0: the rate of change of J q̇ along q̇, by a central
    // difference of the exact Jacobians (relative error about 1e-10).
    double shifted[K];
    const double h = kStep;
    for (int j = 0; j < K; ++j) shifted[j] = q[j] + h * qd[j];
    firstDerivatives(shifted, plus);
    for (int j = 0; j < K; ++j) shifted[j] = q[j] - h * qd[j];
    firstDerivatives(shifted, minus);
    const Eigen::Map<const Eigen::Matrix<double, K, 1>> rates(qd);
    out.rotation = centre.rotation;
    out.translation = centre.translation;
    out.J_omega.resize(3, K);
    out.J_v.resize(3, K);
    out.J_omega = centre.omega;
    out.J_v = centre.v;
    out.alpha_bias = (plus.omega - minus.omega) * rates / (2.0 * h);
    out.accel_bias = (plus.v - minus.v) * rates / (2.0 * h);
  }

 private:
  static constexpr double kStep = 1e-5;

  struct Jacobians {
    Mat3 rotation;
    Vec3 translation;
    Eigen::Matrix<double, 3, K> omega, v;
  };

  /// R, t and their exact Jacobians with K-dimensional dual numbers; ω̂ = (∂R/∂q_j) Rᵀ per
  /// unit rate of input j.
  void firstDerivatives(const double* q, Jacobians& out) const {
    using J = ceres::Jet<double, K>;
    J x[K];
    for (int j = 0; j < K; ++j) x[j] = J(q[j], j);
    Eigen::Matrix<J, 3, 3> r;
    Eigen::Matrix<J, 3, 1> t;
    f_(x, r, t);
    for (int i = 0; i < 3; ++i) {
      out.translation[i] = t[i].a;
      for (int c = 0; c < 3; ++c) out.rotation(i, c) = r(i, c).a;
    }
    for (int j = 0; j < K; ++j) {
      Mat3 dr;
      for (int i = 0; i < 3; ++i) {
        out.v(i, j) = t[i].v[j];
        for (int c = 0; c < 3; ++c) dr(i, c) = r(i, c).v[j];
      }
      out.omega.col(j) = vee(dr * out.rotation.transpose());
    }
  }

  static Vec3 vee(const Mat3& s) {
    return 0.5 * Vec3(s(2, 1) - s(1, 2), s(0, 2) - s(2, 0), s(1, 0) - s(0, 1));
  }
  Functor f_;
};

template <int K, typename Functor>
std::shared_ptr<const DrivenMotion> makeDrivenMotion(Functor f) {
  return std::make_shared<AutoDiffDrivenMotion<Functor, K>>(std::move(f));
}

}  // namespace steercal::dynamics

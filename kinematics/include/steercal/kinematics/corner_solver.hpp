#pragma once
// Exact closed-loop solver of one Model 1 front corner (docs/kinematics.md).
//
// Newton on the four loop-closure equations of corner_kinematics.hpp, warm-started from the
// last solved pose. It follows one assembly branch continuously from the design position:
// when a direct Newton solve from the warm start fails or lands on the other branch, the
// path from the warm start to the target is split into 2, 4, 8, … continuation steps.
//
// solve<T> is templated: with T = double it returns the pose; with T a ceres::Jet whose
// dual parts seed r and z it returns exact derivatives. Newton runs on the real parts; one
// further Newton step in T from the converged solution then gives the implicit-function
// derivatives ∂x/∂(r,z) = −J⁻¹·∂Φ/∂(r,z) exactly, because Φ = 0 there.
//
// A pose that cannot be assembled gets a status and a reason, and no values (its
// coordinates are NaN).

#include <ceres/jet.h>

#include <Eigen/LU>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

#include "steercal/kinematics/corner_geometry.hpp"
#include "steercal/kinematics/corner_kinematics.hpp"

namespace steercal {

enum class PoseStatus : std::uint8_t {
  Ok,
  ZBeyondArmRange,        // the LCA cannot reach this height, or not within its rotation range
  UpperArmOutOfReach,     // the UCA cannot reach the knuckle's upper ball joint at this height
  RackBeyondTravel,       // |r| exceeds the rack travel
  RackBeyondTieRodReach,  // the steering arm cannot reach the tie rod at this rack position
  NewtonNotConverged,
  SingularJacobian,
  BranchFlip,  // converged, but on another assembly branch than the design position's
};

/// The word written in sweep files' `status` column.
std::string_view statusWord(PoseStatus status);

/// |det J| over the product of J's column norms: 1 for orthogonal columns, 0 when J is
/// singular. A scale-free singularity test that costs nothing beyond the LU.
double hadamardRatio(const Eigen::PartialPivLU<Eigen::Matrix4d>& lu, const Eigen::Matrix4d& matrix);

struct CornerSolverOptions {
  int max_newton_iterations = 20;
  double residual_tolerance = 1e-14;  // m, max-norm of the loop residual
  double max_newton_step = 0.5;       // rad; a larger step means leaving the basin
  double min_hadamard_ratio = 1e-8;   // |det J| / Π‖J columns‖; 0 when singular
  int max_continuation_halvings = 6;  // up to 64 continuation steps
  bool enforce_travel_limits = true;  // rack travel and LCA rotation range
};

template <typename T>
struct CornerPose {
  PoseStatus status = PoseStatus::Ok;
  std::string reason;  // empty when ok
  double rack = 0.0;
  double height = 0.0;
  CornerCoordinates<T> coordinates;
  Matrix3<T> knuckle_rotation;
  Vector3<T> lca_ball, uca_ball, tierod_inner, tierod_outer, wheel_centre, spin_axis;
  int newton_iterations = 0;   // summed over continuation steps
  int continuation_steps = 0;  // 1 when the warm start was close enough
  double residual_norm = std::numeric_limits<double>::quiet_NaN();  // max-norm, m
  bool ok() const { return status == PoseStatus::Ok; }
};

/// Positions of all moving points at the given coordinates.
template <typename T>
void assemblePose(const CornerGeometry& g, const CornerCoordinates<T>& q, const T& rack,
                  CornerPose<T>& pose) {
  const KnuckleFrame<T> f = knuckleFrame(g, q.lca_angle, q.loop);
  pose.coordinates = q;
  pose.knuckle_rotation = f.knuckle_rotation;
  pose.lca_ball = f.lca_ball;
  pose.uca_ball = knucklePoint(g, f, g.uca_ball);
  pose.tierod_outer = knucklePoint(g, f, g.tierod_outer);
  pose.tierod_inner = rackPoint(g, rack);
  pose.wheel_centre = knucklePoint(g, f, g.wheel_centre);
  pose.spin_axis = f.knuckle_rotation * toScalar<T>(g.design_spin_axis);
}

class CornerSolver {
 public:
  explicit CornerSolver(const CornerGeometry& geometry, CornerSolverOptions options = {});

  const CornerGeometry& geometry() const { return geometry_; }
  const CornerSolverOptions& options() const { return options_; }

  /// Solves at rack r and wheel height z, warm-started from the last successful solve.
  template <typename T>
  CornerPose<T> solve(const T& rack, const T& height);

  /// Forgets the warm start; the next solve continues from the design position.
  void resetToDesign();

 private:
  struct Solution {
    double rack = 0.0;
    double height = 0.0;
    double lca_angle = 0.0;
    Eigen::Vector4d loop = Eigen::Vector4d::Zero();
  };
  struct Outcome {
    PoseStatus status = PoseStatus::Ok;
    std::string reason;
    int newton_iterations = 0;
    int continuation_steps = 0;
    double residual_norm = std::numeric_limits<double>::quiet_NaN();
  };

  Outcome solveReal(double rack, double height, Solution& solution) const;
  PoseStatus newton(double lca_angle, double rack, Eigen::Vector4d& x, int& iterations,
                    double& residual_norm) const;
  Outcome diagnose(double lca_angle, double rack, double height, PoseStatus last) const;
  bool onDesignBranch(double lca_angle, double rack, const Eigen::Vector4d& x) const;

  CornerGeometry geometry_;
  CornerSolverOptions options_;
  Solution warm_;
};

template <typename T>
CornerPose<T> CornerSolver::solve(const T& rack, const T& height) {
  CornerPose<T> pose;
  pose.rack = scalarValue(rack);
  pose.height = scalarValue(height);
  Solution solution;
  Outcome outcome = solveReal(pose.rack, pose.height, solution);
  pose.status = outcome.status;
  pose.reason = std::move(outcome.reason);
  pose.newton_iterations = outcome.newton_iterations;
  pose.continuation_steps = outcome.continuation_steps;
  pose.residual_norm = outcome.residual_norm;
  if (!pose.ok()) {
    CornerCoordinates<T> unknown;
    unknown.lca_angle = T(std::numeric_limits<double>::quiet_NaN());
    unknown.loop.setConstant(T(std::numeric_limits<double>::quiet_NaN()));
    assemblePose(geometry_, unknown, rack, pose);
    return pose;
  }
  warm_ = solution;

  CornerCoordinates<T> q;
  if constexpr (std::is_same_v<T, double>) {
    q.lca_angle = solution.lca_angle;
    q.loop = solution.loop;
  } else {
    // Implicit-function step on the dual parts (see the header comment).
    const Eigen::Matrix4d inverse =
        loopJacobian(geometry_, solution.lca_angle, solution.rack, solution.loop).inverse();
    lcaAngleFromHeight(geometry_, height, q.lca_angle);
    const LoopVector<T> x = solution.loop.template cast<T>();
    const LoopVector<T> phi = loopResidual(geometry_, q.lca_angle, rack, x);
    q.loop = x - inverse.template cast<T>() * phi;
  }
  assemblePose(geometry_, q, rack, pose);
  return pose;
}

// The scalars the library and its users solve in, compiled once in corner_solver.cpp.
extern template CornerPose<double> CornerSolver::solve(const double&, const double&);
extern template CornerPose<ceres::Jet<double, 2>> CornerSolver::solve(const ceres::Jet<double, 2>&,
                                                                      const ceres::Jet<double, 2>&);

}  // namespace steercal

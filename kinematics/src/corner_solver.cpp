#include "steercal/kinematics/corner_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "steercal/common/units.hpp"

namespace steercal {
namespace {

constexpr double kMm = 1e3;

/// Closest and farthest distance from `point` to the circle of radius `radius` about the
/// line through `centre` along the unit `axis`.
struct DistanceRange {
  double min, max;
  bool contains(double d) const { return d >= min && d <= max; }
};
DistanceRange circleDistanceRange(const Vec3& centre, const Vec3& axis, double radius,
                                  const Vec3& point) {
  const Vec3 w = point - centre;
  const double axial = w.dot(axis);
  const double radial = (w - axial * axis).norm();
  return {std::hypot(axial, radial - radius), std::hypot(axial, radial + radius)};
}

}  // namespace

double hadamardRatio(const Eigen::PartialPivLU<Eigen::Matrix4d>& lu,
                     const Eigen::Matrix4d& matrix) {
  const double columns =
      matrix.col(0).norm() * matrix.col(1).norm() * matrix.col(2).norm() * matrix.col(3).norm();
  return columns > 0.0 ? std::abs(lu.determinant()) / columns : 0.0;
}

std::string_view statusWord(PoseStatus status) {
  switch (status) {
    case PoseStatus::Ok:
      return "ok";
    case PoseStatus::ZBeyondArmRange:
      return "z_beyond_arm_range";
    case PoseStatus::UpperArmOutOfReach:
      return "upper_arm_out_of_reach";
    case PoseStatus::RackBeyondTravel:
      return "rack_beyond_travel";
    case PoseStatus::RackBeyondTieRodReach:
      return "rack_beyond_tie_rod_reach";
    case PoseStatus::NewtonNotConverged:
      return "newton_not_converged";
    case PoseStatus::SingularJacobian:
      return "singular_jacobian";
    case PoseStatus::BranchFlip:
      return "branch_flip";
  }
  return "unknown";
}

CornerSolver::CornerSolver(const CornerGeometry& geometry, CornerSolverOptions options)
    : geometry_(geometry), options_(options) {}

void CornerSolver::resetToDesign() {
  warm_ = Solution{};
}

PoseStatus CornerSolver::newton(double lca_angle, double rack, Eigen::Vector4d& x, int& iterations,
                                double& residual_norm) const {
  Eigen::PartialPivLU<Eigen::Matrix4d> lu;
  int iteration = 0;
  for (;; ++iteration) {
    const KnuckleFrame<double> frame = knuckleFrame(geometry_, lca_angle, x);
    const Eigen::Vector4d phi = loopResidual(geometry_, frame, rack, x);
    residual_norm = phi.lpNorm<Eigen::Infinity>();
    if (residual_norm <= options_.residual_tolerance) {
      iterations += iteration;
      return PoseStatus::Ok;
    }
    if (!std::isfinite(residual_norm) || iteration == options_.max_newton_iterations) break;
    const Eigen::Matrix4d jacobian = loopJacobian(geometry_, frame, rack, x);
    lu.compute(jacobian);
    if (!(hadamardRatio(lu, jacobian) >= options_.min_hadamard_ratio)) {
      iterations += iteration;
      return PoseStatus::SingularJacobian;
    }
    const Eigen::Vector4d step = lu.solve(phi);
    if (!(step.lpNorm<Eigen::Infinity>() <= options_.max_newton_step)) break;
    x -= step;
  }
  iterations += iteration;
  return PoseStatus::NewtonNotConverged;
}

bool CornerSolver::onDesignBranch(double lca_angle, double rack, const Eigen::Vector4d& x) const {
  const BranchIndicators b = branchIndicators(geometry_, lca_angle, rack, x);
  return b.upper * geometry_.design_upper_branch > 0.0 &&
         b.tierod * geometry_.design_tierod_branch > 0.0;
}

CornerSolver::Outcome CornerSolver::solveReal(double rack, double height,
                                              Solution& solution) const {
  const CornerGeometry& g = geometry_;
  Outcome outcome;
  double lca_angle = 0.0;
  if (!lcaAngleFromHeight(g, height, lca_angle)) {
    const double rho = g.lca_height_amplitude, offset = g.lca_height_offset;
    outcome.status = PoseStatus::ZBeyondArmRange;
    outcome.reason = fmt::format(
        "z = {:.1f} mm is beyond the reach of the LCA (LCA_U can move from {:.1f} to {:.1f} mm)",
        height * kMm, (-rho - offset) * kMm, (rho - offset) * kMm);
    return outcome;
  }
  // Limits get a relative allowance of 1e-12 so that a value typed as the limit itself,
  // rounded differently, is not rejected.
  if (options_.enforce_travel_limits &&
      std::abs(lca_angle) > g.lca_rotation_range * (1.0 + 1e-12)) {
    outcome.status = PoseStatus::ZBeyondArmRange;
    outcome.reason = fmt::format(
        "z = {:.1f} mm needs an LCA rotation of {:.2f} deg, beyond the range of +-{:.2f} deg",
        height * kMm, lca_angle * kDegreesPerRadian, g.lca_rotation_range * kDegreesPerRadian);
    return outcome;
  }
  if (options_.enforce_travel_limits && std::abs(rack) > g.rack_travel * (1.0 + 1e-12)) {
    outcome.status = PoseStatus::RackBeyondTravel;
    outcome.reason = fmt::format("r = {:.2f} mm is beyond the rack travel of +-{:.2f} mm",
                                 rack * kMm, g.rack_travel * kMm);
    return outcome;
  }

  // Continuation from the warm start: 1, 2, 4, … equal steps in (r, z).
  PoseStatus last_failure = PoseStatus::NewtonNotConverged;
  for (int level = 0; level <= options_.max_continuation_halvings; ++level) {
    const int steps = 1 << level;
    Eigen::Vector4d x = warm_.loop;
    bool followed = true;
    for (int k = 1; k <= steps && followed; ++k) {
      const double t = static_cast<double>(k) / steps;
      const double rack_k = warm_.rack + t * (rack - warm_.rack);
      double angle_k = lca_angle;
      if (k < steps) lcaAngleFromHeight(g, warm_.height + t * (height - warm_.height), angle_k);
      const PoseStatus status =
          newton(angle_k, rack_k, x, outcome.newton_iterations, outcome.residual_norm);
      if (status != PoseStatus::Ok) {
        last_failure = status;
        followed = false;
      } else if (!onDesignBranch(angle_k, rack_k, x)) {
        last_failure = PoseStatus::BranchFlip;
        followed = false;
      }
    }
    if (followed) {
      outcome.continuation_steps = steps;
      solution = Solution{rack, height, lca_angle, x};
      return outcome;
    }
  }
  Outcome failure = diagnose(lca_angle, rack, height, last_failure);
  failure.newton_iterations = outcome.newton_iterations;
  failure.residual_norm = outcome.residual_norm;
  return failure;
}

CornerSolver::Outcome CornerSolver::diagnose(double lca_angle, double rack, double height,
                                             PoseStatus last) const {
  const CornerGeometry& g = geometry_;
  Outcome outcome;
  const Vec3 lca_ball =
      g.lca_pivot + axisAngleRotation(g.lca_axis, lca_angle) * (g.lca_ball - g.lca_pivot);

  // Upper loop: UCA_U runs on a circle about the UCA axis and must stay at the knuckle's
  // ball-to-ball distance from LCA_U.
  const double ball_to_ball = (g.uca_ball - g.lca_ball).norm();
  const Vec3 arm = g.uca_ball - g.uca_pivot;
  const Vec3 uca_centre = g.uca_pivot + arm.dot(g.uca_axis) * g.uca_axis;
  const double uca_radius = (g.uca_ball - uca_centre).norm();
  const DistanceRange upper = circleDistanceRange(uca_centre, g.uca_axis, uca_radius, lca_ball);
  if (!upper.contains(ball_to_ball)) {
    outcome.status = PoseStatus::UpperArmOutOfReach;
    outcome.reason = fmt::format(
        "loop UCA_U (upper ball joint) at z = {:.1f} mm: the UCA can hold UCA_U between {:.1f} and "
        "{:.1f} mm from LCA_U, the knuckle needs {:.1f} mm",
        height * kMm, upper.min * kMm, upper.max * kMm, ball_to_ball * kMm);
    return outcome;
  }

  // Solve the upper loop in closed form on the design branch (root nearest θ_U = 0):
  // A cos θ + B sin θ = C for the point c + ρ(cos θ u1 + sin θ u2).
  const Vec3 u1 = (g.uca_ball - uca_centre) / uca_radius;
  const Vec3 u2 = g.uca_axis.cross(u1);
  const Vec3 offset = uca_centre - lca_ball;
  const double a = offset.dot(u1), b = offset.dot(u2);
  const double c = (ball_to_ball * ball_to_ball - offset.squaredNorm() - uca_radius * uca_radius) /
                   (2.0 * uca_radius);
  const double phase = std::atan2(b, a);
  const double spread = std::acos(std::clamp(c / std::hypot(a, b), -1.0, 1.0));
  const double root_plus = std::remainder(phase + spread, 2.0 * std::numbers::pi);
  const double root_minus = std::remainder(phase - spread, 2.0 * std::numbers::pi);
  const double uca_angle = std::abs(root_plus) < std::abs(root_minus) ? root_plus : root_minus;
  const Vec3 uca_ball =
      uca_centre + uca_radius * (std::cos(uca_angle) * u1 + std::sin(uca_angle) * u2);

  // Tie-rod loop: with both ball joints fixed the knuckle can only turn about the kingpin
  // line, carrying TIEROD_U on a circle about it.
  const Vec3 kingpin = (uca_ball - lca_ball).normalized();
  const Vec3 design_kingpin = (g.uca_ball - g.lca_ball).normalized();
  const Vec3 lever = g.tierod_outer - g.lca_ball;
  const double axial = lever.dot(design_kingpin);
  const double arm_radius = (lever - axial * design_kingpin).norm();
  const Vec3 rack_point = g.tierod_inner + Vec3(0.0, rack, 0.0);
  const DistanceRange tierod =
      circleDistanceRange(lca_ball + axial * kingpin, kingpin, arm_radius, rack_point);
  if (!tierod.contains(g.tie_rod_length)) {
    outcome.status = PoseStatus::RackBeyondTieRodReach;
    outcome.reason = fmt::format(
        "loop TIEROD_C-TIEROD_U (tie rod) at r = {:.2f} mm, z = {:.1f} mm: the steering arm can "
        "bring TIEROD_U between {:.1f} and {:.1f} mm from the rack end, the tie rod is {:.1f} mm "
        "long",
        rack * kMm, height * kMm, tierod.min * kMm, tierod.max * kMm, g.tie_rod_length * kMm);
    return outcome;
  }

  outcome.status = last;
  const char* what = last == PoseStatus::BranchFlip ? "converged only on another assembly branch"
                     : last == PoseStatus::SingularJacobian ? "met a singular loop Jacobian"
                                                            : "did not converge";
  outcome.reason =
      fmt::format("Newton {} at r = {:.2f} mm, z = {:.1f} mm after up to {} continuation steps",
                  what, rack * kMm, height * kMm, 1 << options_.max_continuation_halvings);
  return outcome;
}

// The scalars the library and its users solve in (the header declares them extern).
template CornerPose<double> CornerSolver::solve(const double&, const double&);
template CornerPose<ceres::Jet<double, 2>> CornerSolver::solve(const ceres::Jet<double, 2>&,
                                                               const ceres::Jet<double, 2>&);

}  // namespace steercal

// The exact Model 1 corner solver: constraint residuals, the design pose, exact derivatives,
// the mirror identity, branch following and the failure statuses.

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "reference_car.hpp"
#include "steercal/common/units.hpp"
#include "steercal/kinematics/characteristics.hpp"
#include "steercal/kinematics/corner_solver.hpp"

namespace steercal {
namespace {

using testing::referenceCar;
using Jet2 = ceres::Jet<double, 2>;

class CornerSolverTest : public ::testing::Test {
 protected:
  const VehicleSpec& spec = referenceCar();
  const CornerGeometry left = makeCornerGeometry(spec, Side::Left);
  const CornerGeometry right = makeCornerGeometry(spec, Side::Right);
};

void expectNear(const Vec3& a, const Vec3& b, double tolerance) {
  EXPECT_LT((a - b).norm(), tolerance) << "a = " << a.transpose() << ", b = " << b.transpose();
}

TEST_F(CornerSolverTest, DesignPoseReproducesTheHardpoints) {
  for (Side side : kBothSides) {
    const FrontCornerSpec& c = spec.front.corner(side);
    CornerSolver solver(makeCornerGeometry(spec, side));
    const CornerPose<double> pose = solver.solve(0.0, 0.0);
    ASSERT_TRUE(pose.ok()) << pose.reason;
    EXPECT_LT(pose.residual_norm, 1e-12);
    expectNear(pose.lca_ball, c[FrontPoint::LCA_U], 1e-12);
    expectNear(pose.uca_ball, c[FrontPoint::UCA_U], 1e-12);
    expectNear(pose.tierod_outer, c[FrontPoint::TIEROD_U], 1e-12);
    expectNear(pose.tierod_inner, c[FrontPoint::TIEROD_C], 1e-12);
    expectNear(pose.wheel_centre, c[FrontPoint::SPINDLE], 1e-12);
    EXPECT_LT(pose.coordinates.loop.norm(), 1e-12);
  }
}

// Every joint is checked through distances the mechanism must preserve, independently of
// the solver's own residual function.
TEST_F(CornerSolverTest, SolvedPosesSatisfyEveryConstraint) {
  for (Side side : kBothSides) {
    const FrontCornerSpec& c = spec.front.corner(side);
    CornerSolver solver(makeCornerGeometry(spec, side));
    auto dist = [&](FrontPoint a, FrontPoint b) { return (c[a] - c[b]).norm(); };
    for (double rack = -0.0745; rack <= 0.0746; rack += 0.0149) {
      for (double height = -0.08; height <= 0.0801; height += 0.02) {
        const CornerPose<double> p = solver.solve(rack, height);
        ASSERT_TRUE(p.ok()) << p.reason;
        const LoopVector<double> phi =
            loopResidual(solver.geometry(), p.coordinates.lca_angle, rack, p.coordinates.loop);
        EXPECT_LT(phi.lpNorm<Eigen::Infinity>(), 1e-12);
        // LCA and UCA revolutes: ball joints keep their distances to both chassis pivots.
        EXPECT_NEAR((p.lca_ball - c[FrontPoint::LCA_F]).norm(),
                    dist(FrontPoint::LCA_U, FrontPoint::LCA_F), 1e-12);
        EXPECT_NEAR((p.lca_ball - c[FrontPoint::LCA_B]).norm(),
                    dist(FrontPoint::LCA_U, FrontPoint::LCA_B), 1e-12);
        EXPECT_NEAR((p.uca_ball - c[FrontPoint::UCA_F]).norm(),
                    dist(FrontPoint::UCA_U, FrontPoint::UCA_F), 1e-12);
        EXPECT_NEAR((p.uca_ball - c[FrontPoint::UCA_B]).norm(),
                    dist(FrontPoint::UCA_U, FrontPoint::UCA_B), 1e-12);
        // Tie rod of fixed length from the displaced rack point.
        EXPECT_NEAR((p.tierod_outer - (c[FrontPoint::TIEROD_C] + Vec3(0, rack, 0))).norm(),
                    dist(FrontPoint::TIEROD_U, FrontPoint::TIEROD_C), 1e-12);
        // The knuckle is rigid.
        EXPECT_NEAR((p.uca_ball - p.lca_ball).norm(), dist(FrontPoint::UCA_U, FrontPoint::LCA_U),
                    1e-12);
        EXPECT_NEAR((p.tierod_outer - p.lca_ball).norm(),
                    dist(FrontPoint::TIEROD_U, FrontPoint::LCA_U), 1e-12);
        EXPECT_NEAR((p.tierod_outer - p.uca_ball).norm(),
                    dist(FrontPoint::TIEROD_U, FrontPoint::UCA_U), 1e-12);
        EXPECT_NEAR((p.wheel_centre - p.lca_ball).norm(),
                    dist(FrontPoint::SPINDLE, FrontPoint::LCA_U), 1e-12);
        EXPECT_NEAR((p.wheel_centre - p.uca_ball).norm(),
                    dist(FrontPoint::SPINDLE, FrontPoint::UCA_U), 1e-12);
        // z is the vertical travel of LCA_U.
        EXPECT_NEAR(p.lca_ball.z() - c[FrontPoint::LCA_U].z(), height, 1e-14);
        EXPECT_NEAR(p.spin_axis.norm(), 1.0, 1e-14);
      }
    }
  }
}

TEST_F(CornerSolverTest, AnalyticJacobianMatchesAutomaticDifferentiation) {
  using Jet4 = ceres::Jet<double, 4>;
  const Eigen::Vector4d x(0.05, -0.02, 0.03, 0.4);
  const double lca_angle = 0.07, rack = 0.02;
  LoopVector<Jet4> xj;
  for (int i = 0; i < 4; ++i) xj[i] = Jet4(x[i], i);
  const LoopVector<Jet4> phi = loopResidual(left, Jet4(lca_angle), Jet4(rack), xj);
  const Eigen::Matrix4d analytic = loopJacobian(left, lca_angle, rack, x);
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col)
      EXPECT_NEAR(analytic(row, col), phi[row].v[col], 1e-14) << row << "," << col;
}

TEST_F(CornerSolverTest, ExactDerivativesMatchCentralDifferences) {
  const double h = 1e-6;
  for (const CornerGeometry* g : {&left, &right}) {
    for (auto [rack, height] : {std::pair{0.0, 0.0}, {0.03, -0.05}, {-0.06, 0.07}, {0.07, 0.06}}) {
      CornerSolver solver(*g);
      const CornerPose<Jet2> pose = solver.solve(Jet2(rack, 0), Jet2(height, 1));
      ASSERT_TRUE(pose.ok()) << pose.reason;
      const CornerCharacteristics<Jet2> exact = characteristics(*g, pose, 0.05);
      auto at = [&](double r, double z) {
        const CornerPose<double> p = solver.solve(r, z);
        return std::pair{characteristics(*g, p, 0.05), p};
      };
      const auto [rp, prp] = at(rack + h, height);
      const auto [rm, prm] = at(rack - h, height);
      const auto [zp, pzp] = at(rack, height + h);
      const auto [zm, pzm] = at(rack, height - h);
      const double tol = 1e-6;
      EXPECT_NEAR(exact.delta_chassis.v[0], (rp.delta_chassis - rm.delta_chassis) / (2 * h), tol);
      EXPECT_NEAR(exact.delta_chassis.v[1], (zp.delta_chassis - zm.delta_chassis) / (2 * h), tol);
      EXPECT_NEAR(exact.gamma_road.v[0], (rp.gamma_road - rm.gamma_road) / (2 * h), tol);
      EXPECT_NEAR(exact.gamma_road.v[1], (zp.gamma_road - zm.gamma_road) / (2 * h), tol);
      EXPECT_NEAR(exact.trail.v[1], (zp.trail - zm.trail) / (2 * h), tol);
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(pose.coordinates.loop[i].v[0],
                    (prp.coordinates.loop[i] - prm.coordinates.loop[i]) / (2 * h), tol);
        EXPECT_NEAR(pose.coordinates.loop[i].v[1],
                    (pzp.coordinates.loop[i] - pzm.coordinates.loop[i]) / (2 * h), tol);
      }
      // The derivative step leaves the values where Newton put them.
      const CornerPose<double> plain = solver.solve(rack, height);
      EXPECT_NEAR(exact.delta_chassis.a, characteristics(*g, plain, 0.05).delta_chassis, 1e-14);
    }
  }
}

// For a car symmetric in y: δ_R(z, r) = −δ_L(z, −r) and γ_R(z, r) = γ_L(z, −r).
TEST_F(CornerSolverTest, LeftRightMirrorIdentity) {
  CornerSolver solve_left(left), solve_right(right);
  for (double rack = -0.07; rack <= 0.0701; rack += 0.01) {
    for (double height = -0.08; height <= 0.0801; height += 0.04) {
      const auto l = characteristics(left, solve_left.solve(-rack, height), 0.0);
      const auto r = characteristics(right, solve_right.solve(rack, height), 0.0);
      EXPECT_NEAR(r.delta_chassis, -l.delta_chassis, 1e-12) << rack << " " << height;
      EXPECT_NEAR(r.gamma_chassis, l.gamma_chassis, 1e-12);
      EXPECT_NEAR(r.toe, l.toe, 1e-12);
      EXPECT_NEAR(r.scrub_radius, l.scrub_radius, 1e-12);
    }
  }
}

TEST_F(CornerSolverTest, BigJumpFollowsTheSameBranchAsSmallSteps) {
  CornerSolver jump(left), walk(left);
  const double rack = -0.0745, height = -0.08;
  const CornerPose<double> jumped = jump.solve(rack, height);
  ASSERT_TRUE(jumped.ok()) << jumped.reason;
  CornerPose<double> walked;
  for (int k = 1; k <= 100; ++k) walked = walk.solve(rack * k / 100.0, height * k / 100.0);
  ASSERT_TRUE(walked.ok());
  EXPECT_LT((jumped.coordinates.loop - walked.coordinates.loop).norm(), 1e-12);
  EXPECT_GT(jumped.continuation_steps, 0);
}

TEST_F(CornerSolverTest, RackBeyondTravelAndBeyondTieRodReach) {
  CornerSolver limited(left);
  const CornerPose<double> past_stop = limited.solve(0.08, 0.0);
  EXPECT_EQ(past_stop.status, PoseStatus::RackBeyondTravel);
  EXPECT_NE(past_stop.reason.find("rack travel"), std::string::npos) << past_stop.reason;

  CornerSolverOptions free;
  free.enforce_travel_limits = false;
  CornerSolver unlimited(left, free);
  const CornerPose<double> pose = unlimited.solve(-0.2, 0.0);
  EXPECT_EQ(pose.status, PoseStatus::RackBeyondTieRodReach) << pose.reason;
  EXPECT_EQ(statusWord(pose.status), "rack_beyond_tie_rod_reach");
  EXPECT_NE(pose.reason.find("TIEROD_C-TIEROD_U"), std::string::npos) << pose.reason;
  EXPECT_TRUE(std::isnan(pose.coordinates.loop[0])) << "a failed pose must carry no values";
  EXPECT_TRUE(std::isnan(pose.wheel_centre.x()));
  // And the solver carries on from its last good pose.
  const CornerPose<double> after = unlimited.solve(0.01, 0.0);
  CornerSolver fresh(left);
  ASSERT_TRUE(after.ok());
  EXPECT_LT((after.coordinates.loop - fresh.solve(0.01, 0.0).coordinates.loop).norm(), 1e-12);
}

TEST_F(CornerSolverTest, HeightBeyondTheArm) {
  CornerSolver solver(left);
  const CornerPose<double> unreachable = solver.solve(0.0, 0.6);
  EXPECT_EQ(unreachable.status, PoseStatus::ZBeyondArmRange);
  EXPECT_NE(unreachable.reason.find("beyond the reach of the LCA"), std::string::npos)
      << unreachable.reason;
  const double range = spec.front.lca_rotation_range;
  // Just past the rotation range, in bump.
  const double a = left.lca_height_amplitude, phase = left.lca_height_phase;
  const double z_at_range = a * std::cos(range * 1.01 - phase) - a * std::cos(phase);
  const CornerPose<double> past = solver.solve(0.0, z_at_range);
  EXPECT_EQ(past.status, PoseStatus::ZBeyondArmRange);
  EXPECT_NE(past.reason.find("LCA rotation"), std::string::npos) << past.reason;
  const double z_inside = a * std::cos(range * 0.99 - phase) - a * std::cos(phase);
  EXPECT_TRUE(solver.solve(0.0, z_inside).ok());
  EXPECT_NEAR(solver.solve(0.0, z_inside).coordinates.lca_angle, range * 0.99, 1e-12);
}

/// The root other than `skip` of f on (skip, skip + 2π), by bisection on a sign change.
template <typename F>
double otherRoot(F f, double skip) {
  double a = skip + 0.05, fa = f(a);
  for (double b = a + 0.01; b < skip + 2 * std::numbers::pi - 0.05; b += 0.01) {
    const double fb = f(b);
    if (fa * fb <= 0) {
      for (int i = 0; i < 100; ++i) {
        const double m = 0.5 * (a + b), fm = f(m);
        (fa * fm <= 0 ? b : a) = m;
        if (fa * fm > 0) fa = fm;
      }
      return 0.5 * (a + b);
    }
    a = b;
    fa = fb;
  }
  ADD_FAILURE() << "no second root";
  return skip;
}

/// ZYX Cardan angles (α, β, ψ) of R = Rz(ψ)·Ry(β)·Rx(α).
Eigen::Vector3d cardanAngles(const Mat3& r) {
  return {std::atan2(r(2, 1), r(2, 2)), -std::asin(r(2, 0)), std::atan2(r(1, 0), r(0, 0))};
}

// Each loop closes in two ways (two circle–sphere intersections). The indicator of each loop
// has opposite signs on the two, which is how the solver tells a branch flip.
TEST_F(CornerSolverTest, BranchIndicatorsSeparateTheTwoAssemblies) {
  const BranchIndicators design = branchIndicators(left, 0.0, 0.0, Eigen::Vector4d::Zero());
  EXPECT_GT(design.upper * left.design_upper_branch, 0.0);
  EXPECT_GT(design.tierod * left.design_tierod_branch, 0.0);

  const double ball_to_ball = (left.uca_ball - left.lca_ball).norm();
  const double other_uca = otherRoot(
      [&](double t) { return (upperArmBall(left, t) - left.lca_ball).norm() - ball_to_ball; }, 0.0);
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  x[0] = other_uca;
  EXPECT_LT(branchIndicators(left, 0.0, 0.0, x).upper * design.upper, 0.0);

  const Vec3 kingpin = (left.uca_ball - left.lca_ball).normalized();
  auto tierodGap = [&](double turn) {
    const Vec3 outer =
        left.lca_ball + axisAngleRotation(kingpin, turn) * (left.tierod_outer - left.lca_ball);
    return (outer - left.tierod_inner).norm() - left.tie_rod_length;
  };
  const double other_turn = otherRoot(tierodGap, 0.0);
  Eigen::Vector4d y = Eigen::Vector4d::Zero();
  y.tail<3>() = cardanAngles(axisAngleRotation(kingpin, other_turn));
  EXPECT_LT(loopResidual(left, 0.0, 0.0, y).norm(), 1e-9) << "the other assembly closes both loops";
  EXPECT_LT(branchIndicators(left, 0.0, 0.0, y).tierod * design.tierod, 0.0);
}

TEST_F(CornerSolverTest, SteeringDirectionAndLockAngles) {
  CornerSolver solver(left);
  const auto centre = characteristics(left, solver.solve(Jet2(0.0, 0), Jet2(0.0, 1)), 0.0);
  // docs/reference-car.md: with this geometry +r steers right.
  EXPECT_LT(centre.delta_chassis.v[0], 0.0);
  const double full_left_turn =
      characteristics(left, solver.solve(-0.0745, 0.0), 0.0).delta_chassis;
  EXPECT_GT(full_left_turn, 30 * kRadiansPerDegree);
  EXPECT_LT(full_left_turn, 50 * kRadiansPerDegree);
}

}  // namespace
}  // namespace steercal

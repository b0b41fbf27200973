// Suspension characteristics against hand calculations and closed forms.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "reference_car.hpp"
#include "steercal/common/units.hpp"
#include "steercal/kinematics/characteristics.hpp"

namespace steercal {
namespace {

using testing::referenceCar;

CornerCharacteristics<double> at(const CornerGeometry& g, double rack, double height, double roll) {
  CornerSolver solver(g);
  const CornerPose<double> pose = solver.solve(rack, height);
  EXPECT_TRUE(pose.ok()) << pose.reason;
  return characteristics(g, pose, roll);
}

TEST(Characteristics, DesignToeIsZeroAndCamberIsPointEightDegrees) {
  for (Side side : kBothSides) {
    const CornerGeometry g = makeCornerGeometry(referenceCar(), side);
    const auto c = at(g, 0.0, 0.0, 0.0);
    EXPECT_NEAR(c.toe, 0.0, 1e-14);
    EXPECT_NEAR(c.delta_chassis, 0.0, 1e-14);
    EXPECT_NEAR(c.gamma_chassis, 0.8 * kRadiansPerDegree, 1e-14);
    EXPECT_NEAR(c.wheel_centre_travel, 0.0, 1e-14);
  }
}

// Kingpin axis LCA_U → UCA_U, by hand: caster from its side view, KPI from its front view.
TEST(Characteristics, CasterAndKingpinInclinationAtDesignMatchTheHardpoints) {
  const VehicleSpec& spec = referenceCar();
  for (Side side : kBothSides) {
    const FrontCornerSpec& c = spec.front.corner(side);
    const Vec3 k = c[FrontPoint::UCA_U] - c[FrontPoint::LCA_U];
    const double inboard = -sideSign(side) * k.y();  // lean of the top toward the car
    const double rearward = -k.x();
    const auto ch = at(makeCornerGeometry(spec, side), 0.0, 0.0, 0.0);
    EXPECT_NEAR(ch.caster, std::atan(rearward / k.z()), 1e-13);
    EXPECT_NEAR(ch.kingpin_inclination, std::atan(inboard / k.z()), 1e-13);
  }
  // Numbers for the reference car, by hand from docs/reference-car.md: k = (−0.038, −0.057, 0.307).
  const auto left = at(makeCornerGeometry(spec, Side::Left), 0.0, 0.0, 0.0);
  EXPECT_NEAR(left.caster, std::atan(0.038 / 0.307), 1e-12);
  EXPECT_NEAR(left.kingpin_inclination, std::atan(0.057 / 0.307), 1e-12);
}

// Scrub radius and trail at design by hand: the contact point of a wheel cambered by γ lies
// R·sin γ inboard of the wheel centre and R·cos γ below it; the kingpin axis meets that
// ground plane ahead of and slightly outboard of it.
TEST(Characteristics, ScrubRadiusAndTrailAtDesignByHand) {
  const VehicleSpec& spec = referenceCar();
  const FrontCornerSpec& c = spec.front.corner(Side::Left);
  const double radius = spec.tyres.front.unloaded_radius, camber = c.alignment.camber;
  const Vec3 contact =
      c[FrontPoint::SPINDLE] + Vec3(0.0, -radius * std::sin(camber), -radius * std::cos(camber));
  const Vec3 lower = c[FrontPoint::LCA_U], k = c[FrontPoint::UCA_U] - lower;
  const Vec3 ground = lower + k * ((contact.z() - lower.z()) / k.z());
  const auto ch = at(makeCornerGeometry(spec, Side::Left), 0.0, 0.0, 0.0);
  EXPECT_NEAR(ch.scrub_radius, contact.y() - ground.y(), 1e-12);
  EXPECT_NEAR(ch.trail, ground.x() - contact.x(), 1e-12);
  const auto right = at(makeCornerGeometry(spec, Side::Right), 0.0, 0.0, 0.0);
  EXPECT_NEAR(right.scrub_radius, ch.scrub_radius, 1e-12);
  EXPECT_NEAR(right.trail, ch.trail, 1e-12);
}

TEST(Characteristics, RoadFrameEqualsChassisFrameWithoutRoll) {
  for (Side side : kBothSides) {
    const CornerGeometry g = makeCornerGeometry(referenceCar(), side);
    CornerSolver solver(g);
    for (double rack = -0.07; rack <= 0.0701; rack += 0.035) {
      for (double height = -0.08; height <= 0.0801; height += 0.04) {
        const auto c = characteristics(g, solver.solve(rack, height), 0.0);
        EXPECT_EQ(c.delta_road, c.delta_chassis);
        EXPECT_EQ(c.gamma_road, c.gamma_chassis);
      }
    }
  }
}

// With zero toe, rolling the chassis by φ (left side up) tilts both wheels toward the right:
// the left wheel's camber falls by φ and the right wheel's rises by φ, exactly.
TEST(Characteristics, RoadFrameCamberUnderRollClosedForm) {
  for (double roll : {-6 * kRadiansPerDegree, -1 * kRadiansPerDegree, 2.5 * kRadiansPerDegree,
                      6 * kRadiansPerDegree}) {
    const auto left = at(makeCornerGeometry(referenceCar(), Side::Left), 0.0, 0.0, roll);
    const auto right = at(makeCornerGeometry(referenceCar(), Side::Right), 0.0, 0.0, roll);
    EXPECT_NEAR(left.gamma_road, 0.8 * kRadiansPerDegree - roll, 1e-13);
    EXPECT_NEAR(right.gamma_road, 0.8 * kRadiansPerDegree + roll, 1e-13);
    EXPECT_NEAR(left.delta_road, 0.0, 1e-13);
  }
}

// δ_R(z, r, φ) = −δ_L(z, −r, −φ) and γ_R(z, r, φ) = γ_L(z, −r, −φ) for a symmetric car.
TEST(Characteristics, RoadFrameMirrorIdentity) {
  const CornerGeometry left = makeCornerGeometry(referenceCar(), Side::Left);
  const CornerGeometry right = makeCornerGeometry(referenceCar(), Side::Right);
  for (double roll : {-5 * kRadiansPerDegree, 3 * kRadiansPerDegree}) {
    for (double rack : {-0.05, 0.02}) {
      const auto r = at(right, rack, 0.04, roll);
      const auto l = at(left, -rack, 0.04, -roll);
      EXPECT_NEAR(r.delta_road, -l.delta_road, 1e-12);
      EXPECT_NEAR(r.gamma_road, l.gamma_road, 1e-12);
    }
  }
}

// docs/reference-car.md: the lowered TIEROD_C gives bump toe-out of about 0.24° per 25 mm of LCA_U
// travel.
TEST(Characteristics, BumpToeOutOfTheReferenceCar) {
  for (Side side : kBothSides) {
    const CornerGeometry g = makeCornerGeometry(referenceCar(), side);
    const double toe_change = at(g, 0.0, 0.025, 0.0).toe - at(g, 0.0, 0.0, 0.0).toe;
    EXPECT_LT(toe_change, -0.20 * kRadiansPerDegree);
    EXPECT_GT(toe_change, -0.28 * kRadiansPerDegree);
  }
}

}  // namespace
}  // namespace steercal

// The tyre law of docs/forces.md in closed-form cases, and maneuver files: shapes, units and
// error messages.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "reference_car.hpp"
#include "steercal/dynamics/vehicle/maneuver.hpp"
#include "steercal/dynamics/vehicle/tyre.hpp"

namespace steercal::dynamics {
namespace {

const TyreSpec& tyre() {
  return steercal::testing::referenceCar().tyres.front;
}

/// A wheel upright at the given deflection, rolling along x at 20 m/s with a lateral
/// velocity `vy` (so tan α = vy/√(20² + v_α²), v_α = 0.5 m/s the low-speed floor).
/// In slip mode, with the contact patch deflected by `patch`, m.
TyreForces<double> rolling(double deflection, double vy,
                           LongitudinalMode mode = LongitudinalMode::Rolling,
                           double spin_factor = 1.0, double patch = 0.0) {
  const double radius = tyre().unloaded_radius - deflection;
  return tyreForces<double>(tyre(), mode, Vec3(0, 0, radius), Vec3::UnitY(), Vec3(20.0, vy, 0.0),
                            Vec3::Zero(), spin_factor * 20.0 / radius, patch);
}

TEST(Tyre, VerticalSpringAndNoForceInTheAir) {
  const TyreForces<double> f = rolling(0.01, 0.0);
  EXPECT_NEAR(f.fz, tyre().vertical_stiffness * 0.01, 1e-9);
  EXPECT_NEAR(f.fy, 0.0, 1e-9);
  const TyreForces<double> air = rolling(-0.01, 1.0);
  EXPECT_EQ(air.fz, 0.0);
  EXPECT_EQ(air.fy, 0.0);
  EXPECT_EQ(air.fx, 0.0);
}

// A wheel landing at 2 m/s: the vertical force rises from zero with the deflection, its
// damping share growing over the first millimetre, so that touchdown has no step in force;
// leaving the ground at the same speed, the tyre never pulls.
TEST(Tyre, LandsWithoutAStepInForceAndNeverPulls) {
  auto vertical = [](double deflection, double down_speed) {
    const double radius = tyre().unloaded_radius - deflection;
    return tyreForces<double>(tyre(), LongitudinalMode::Rolling, Vec3(0, 0, radius), Vec3::UnitY(),
                              Vec3(20.0, 0.0, -down_speed), Vec3::Zero(), 20.0 / radius)
        .fz;
  };
  const double k = tyre().vertical_stiffness, c = tyre().vertical_damping;
  for (double deflection : {1e-7, 1e-5, 1e-4, 5e-4}) {
    // Spring and damping both vanish with the deflection: at most k·Δ + c·v·Δ/1 mm.
    EXPECT_NEAR(vertical(deflection, 2.0), k * deflection + c * 2.0 * deflection / 1e-3,
                1e-9 * k * deflection)
        << deflection;
    EXPECT_GE(vertical(deflection, -2.0), 0.0) << deflection;
  }
  EXPECT_LT(vertical(1e-7, 2.0), 0.1);                               // N: no step at contact
  EXPECT_NEAR(vertical(0.002, 2.0), k * 0.002 + c * 2.0, 1e-9 * k);  // full damping beyond 1 mm
}

TEST(Tyre, FialaCubicMatchesItsClosedForm) {
  const double fz = tyre().nominal_load, deflection = fz / tyre().vertical_stiffness;
  const double c = tyre().cornering_stiffness, mu = tyre().friction_coefficient;
  // At nominal load the load-sensitivity law gives C_α,nom exactly.
  const double vx = std::sqrt(20.0 * 20.0 + 0.25);
  for (double vy : {0.05, 0.4, 1.0}) {
    const double a = vy / vx;
    const double expected =
        -c * a + c * c / (3 * mu * fz) * a * a - c * c * c / (27 * mu * mu * fz * fz) * a * a * a;
    const TyreForces<double> f = rolling(deflection, vy);
    EXPECT_NEAR(f.fy, expected, 1e-6 * fz) << "vy " << vy;
    // Odd in the slip angle.
    EXPECT_NEAR(rolling(deflection, -vy).fy, -f.fy, 1e-9 * fz);
  }
  // Small slip: the linear cornering stiffness; sliding: μ·Fz.
  EXPECT_NEAR(rolling(deflection, 1e-4).fy / (1e-4 / vx), -c, 1e-4 * c);
  EXPECT_NEAR(rolling(deflection, 10.0).fy, -mu * fz, 1e-9 * fz);
  // The aligning moment: −t_p(α)·Fy, with t_p falling linearly to zero at α_sl.
  const TyreForces<double> f = rolling(deflection, 0.4);
  const double sliding = std::atan(3 * mu * fz / c);
  EXPECT_NEAR(f.mz, -tyre().pneumatic_trail * (1 - std::atan(0.4 / vx) / sliding) * f.fy_slip,
              1e-9);
  EXPECT_EQ(rolling(deflection, 10.0).mz, 0.0);
}

// At standstill the slip angle stays finite: a small sideways creep gives a small force.
TEST(Tyre, NoSkidAtStandstill) {
  const double fz = tyre().nominal_load, deflection = fz / tyre().vertical_stiffness;
  const TyreForces<double> f = tyreForces<double>(
      tyre(), LongitudinalMode::Rolling, Vec3(0, 0, tyre().unloaded_radius - deflection),
      Vec3::UnitY(), Vec3(0.0, 1e-6, 0.0), Vec3::Zero(), 0.0);
  EXPECT_NEAR(f.fy, -tyre().cornering_stiffness * 1e-6 / 0.5, 1e-6 * fz);
}

TEST(Tyre, LoadSensitivityAndCamberThrust) {
  const double fz = 2 * tyre().nominal_load, deflection = fz / tyre().vertical_stiffness;
  const double expected =
      tyre().cornering_stiffness * std::sin(2 * std::atan(1.0)) / std::sin(2 * std::atan(0.5));
  EXPECT_NEAR(rolling(deflection, 1e-4).fy / (1e-4 / std::sqrt(400.25)), -expected,
              1e-4 * expected);  // the cubic bends at 2e-5
  // A wheel leaning left (top towards +y: the spin axis tilted down on its +y end) is pushed
  // left, with C_γ·ε scaled by Fz/Fz,nom.
  const double lean = 0.02;
  const Vec3 s(0.0, std::cos(lean), -std::sin(lean));
  const double centre_height = tyre().unloaded_radius * std::cos(lean) - 0.01;
  const TyreForces<double> f =
      tyreForces<double>(tyre(), LongitudinalMode::Rolling, Vec3(0, 0, centre_height), s,
                         Vec3(20, 0, 0), Vec3::Zero(), 0.0);
  EXPECT_NEAR(f.camber, lean, 1e-12);
  EXPECT_NEAR(f.deflection, 0.01, 1e-12);
  EXPECT_NEAR(f.fy, tyre().camber_stiffness * lean * f.fz / tyre().nominal_load, 1e-9);
}

TEST(Tyre, RollingResistanceAndSlipMode) {
  const double deflection = 0.015;
  const TyreForces<double> f = rolling(deflection, 0.0);
  EXPECT_NEAR(f.fx, -tyre().rolling_resistance * f.fz, 1e-4 * f.fz);  // v_x = 20 m/s ≫ v_ε
  // Slip mode, transient: free rolling with the patch undeflected gives no force and leaves
  // the patch as it is.
  const double sigma = *tyre().longitudinal_relaxation_length;
  const TyreForces<double> free = rolling(deflection, 0.0, LongitudinalMode::Slip);
  EXPECT_NEAR(free.fx, 0.0, 1e-9);
  EXPECT_NEAR(free.patch_deflection_rate, 0.0, 1e-12);
  // A wheel spinning 1 % fast deflects its patch at the slip velocity, 0.2 m/s; once the patch
  // holds σ·κ it deflects no further and pushes with the steady law's C_κ·κ.
  const TyreForces<double> starting = rolling(deflection, 0.0, LongitudinalMode::Slip, 1.01);
  EXPECT_NEAR(starting.fx, 0.0, 1e-9);
  EXPECT_NEAR(starting.patch_deflection_rate, 0.01 * 20.0, 1e-9);
  const TyreForces<double> driven =
      rolling(deflection, 0.0, LongitudinalMode::Slip, 1.01, 0.01 * sigma);
  EXPECT_NEAR(driven.patch_deflection_rate, 0.0, 1e-9);
  EXPECT_NEAR(driven.fx, tyre().longitudinal_stiffness * driven.fz / tyre().nominal_load * 0.01,
              1e-6 * driven.fz);
  // The friction ellipse holds the resultant to μ·Fz, and a sliding patch deflects no further.
  const double sliding_patch = 0.5 * sigma;
  const TyreForces<double> locked =
      rolling(deflection, 3.0, LongitudinalMode::Slip, 0.0, -sliding_patch);
  EXPECT_NEAR(std::hypot(locked.fx, locked.fy), tyre().friction_coefficient * locked.fz,
              1e-9 * locked.fz);
  EXPECT_EQ(locked.patch_deflection_rate, 0.0);
}

TEST(Maneuver, ReferenceFileAndRampShape) {
  const Maneuver m = loadManeuverFile(STEERCAL_SOURCE_DIR "/data/maneuvers/step-steer-100kph.yaml");
  EXPECT_NEAR(m.initial_speed, 100 / 3.6, 1e-12);
  EXPECT_EQ(m.duration, 5.0);
  EXPECT_FALSE(m.speed_hold);
  double r, rdot, rddot;
  rackMotion(m, 0.008, 0.4, r, rdot, rddot);
  EXPECT_EQ(r, 0.0);
  rackMotion(m, 0.008, 0.6, r, rdot, rddot);
  EXPECT_NEAR(r, -0.003, 1e-15);
  EXPECT_NEAR(rdot, -0.03, 1e-15);
  rackMotion(m, 0.008, 3.0, r, rdot, rddot);
  EXPECT_EQ(r, -0.006);
  EXPECT_EQ(rdot, 0.0);
}

TEST(Maneuver, SineTableAndSteeringWheelInput) {
  const Maneuver sine = parseManeuverText(
      "schema: steercal.maneuver/1\ninitial_speed: 20\nduration: 5\nsteering: {input: "
      "steering_wheel, shape: sine, start: 1, "
      "amplitude_deg: 90, frequency: 0.5, cycles: 1}\n",
      "sine.yaml");
  double r, rdot, rddot;
  rackMotion(sine, 0.008, 1.5, r, rdot, rddot);  // a quarter period: the peak
  EXPECT_NEAR(r, 0.008 * std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(rdot, 0.0, 1e-12);
  rackMotion(sine, 0.008, 3.5, r, rdot, rddot);  // after its one cycle
  EXPECT_EQ(r, 0.0);
  const Maneuver table = parseManeuverText(
      "schema: steercal.maneuver/1\ninitial_speed_kph: 50\nduration: 5\nsteering: {input: rack, "
      "shape: table, times: [0, 1, 2, 3], "
      "values: [0, 0.002, 0.001, 0]}\n",
      "table.yaml");
  for (auto [t, v] : {std::pair{1.0, 0.002}, std::pair{2.0, 0.001}, std::pair{4.0, 0.0}}) {
    rackMotion(table, 0.008, t, r, rdot, rddot);
    EXPECT_NEAR(r, v, 1e-15) << "t = " << t;
  }
}

TEST(Maneuver, ErrorsNameTheFileTheFieldTheValueAndTheRule) {
  auto error = [](const std::string& text) {
    try {
      parseManeuverText(text, "bad.yaml");
    } catch (const ManeuverFileError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string head = "schema: steercal.maneuver/1\ninitial_speed_kph: 100\nduration: 5\n";
  std::string e = error(
      head + "steering: {input: rack, shape: ramp_step, start: 0.7, end: 0.5, value: 0.01}\n");
  EXPECT_NE(e.find("bad.yaml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("steering.end"), std::string::npos) << e;
  EXPECT_NE(e.find("a time after start"), std::string::npos) << e;
  e = error(head + "steering: {input: rack, shape: ramp_step, start: 0.5, end: 0.7, valu: 0.01}\n");
  EXPECT_NE(e.find("steering.valu"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  e = error(
      "schema: steercal.maneuver/1\ninitial_speed_kph: -5\nduration: 5\nsteering: {input: rack, "
      "shape: sine, start: 0, "
      "amplitude: 0.001, frequency: 1}\n");
  EXPECT_NE(e.find("initial_speed_kph"), std::string::npos) << e;
  EXPECT_NE(e.find("-5"), std::string::npos) << e;
  e = error(head + "steering: {input: wheel, shape: sine}\n");
  EXPECT_NE(e.find("rack, steering_wheel or steering_wheel_torque"), std::string::npos) << e;
  e = error(head + "steering: {input: rack, shape: table, times: [0, 2, 1], values: [0, 1, 2]}\n");
  EXPECT_NE(e.find("steering.times[2]"), std::string::npos) << e;
}

/// The problem lines of a maneuver file that must be refused.
std::vector<std::string> maneuverProblems(const std::string& text) {
  try {
    parseManeuverText(text, "bad.yaml");
  } catch (const ManeuverFileError& e) {
    return e.problems();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return {};
}

TEST(Maneuver, RefusesADuplicateKey) {
  const auto problems = maneuverProblems(
      "schema: steercal.maneuver/1\nduration: 5\ninitial_speed: 20\nduration: 6\n"
      "steering: {input: rack, shape: ramp_step, start: 0, end: 1, value: 0.01}\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], "bad.yaml:4:1: duration: got a duplicate key; expected each key once");
}

TEST(Maneuver, ReportsEveryProblemAtOnceInFileOrder) {
  const auto problems = maneuverProblems(
      "schema: steercal.maneuver/1\ninitial_speed: \"20\"\nduration: -1\nspeed_hold: \"yes\"\n"
      "steering: {input: rack, shape: sine, start: 0, amplitude: 0.001, frequncy: 1}\n");
  ASSERT_EQ(problems.size(), 5u) << ::testing::PrintToString(problems);
  // A quoted number is a string, and so is a quoted bool.
  EXPECT_EQ(problems[0], "bad.yaml:2:16: initial_speed: got \"20\"; expected a number in m/s");
  EXPECT_EQ(problems[1],
            "bad.yaml:3:11: duration: got -1; expected a positive number up to 100000 s: a "
            "maneuver lasts "
            "seconds to minutes (1e5 s is more than a day)");
  EXPECT_EQ(problems[2], "bad.yaml:4:13: speed_hold: got \"yes\"; expected true or false");
  EXPECT_NE(problems[3].find("steering.frequency: got nothing (key missing)"), std::string::npos);
  EXPECT_NE(problems[4].find("steering.frequncy: got an unknown key; expected a key of steering; "
                             "did you mean frequency?"),
            std::string::npos)
      << problems[4];
}

TEST(Maneuver, RefusesASecondDocument) {
  const auto problems = maneuverProblems(
      "schema: steercal.maneuver/1\ninitial_speed: 20\nduration: 5\n"
      "steering: {input: rack, shape: ramp_step, start: 0, end: 1, value: 0.01}\n---\nduration: "
      "6\n");
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("bad.yaml:6:1: document 2: got a second YAML document"),
            std::string::npos)
      << problems[0];
}

TEST(Maneuver, ReadsTheShippedFilesAsBefore) {
  const Maneuver step =
      loadManeuverFile(std::string(STEERCAL_SOURCE_DIR) + "/data/maneuvers/step-steer-100kph.yaml");
  EXPECT_EQ(step.initial_speed, 100.0 / 3.6);
  EXPECT_GT(step.duration, 0.0);
  EXPECT_THROW(loadManeuverFile("/nonexistent/m.yaml"), ManeuverFileError);
}

}  // namespace
}  // namespace steercal::dynamics

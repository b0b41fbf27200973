// Vehicle file loading: the bundled reference car, unit handling, mirroring, and the
// messages for malformed files. Malformed files are made by editing the reference text,
// so each one differs from a valid file in exactly the way the test names.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "steercal/common/units.hpp"
#include "steercal/kinematics/validate.hpp"
#include "steercal/kinematics/vehicle_file.hpp"

namespace steercal {
namespace {

const std::string kVehicles = std::string(STEERCAL_SOURCE_DIR) + "/data/vehicles/";
const std::string kSource = "ref.yaml";  // source name of the edited texts

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

const std::string& referenceText() {
  static const std::string text = readFile(kVehicles + "reference.yaml");
  return text;
}

/// `text` with `from` (which must occur exactly once) replaced by `to`.
std::string edited(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "not in the reference file: " << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos)
      << "not unique in the reference file: " << from;
  if (at == std::string::npos) return text;
  return text.substr(0, at) + to + text.substr(at + from.size());
}

std::string edited(const std::string& from, const std::string& to) {
  return edited(referenceText(), from, to);
}

/// "ref.yaml:LINE:" of the first occurrence of `needle`; with `column_offset`, also the
/// column that many characters into the needle, as "ref.yaml:LINE:COL:".
std::string at(const std::string& text, const std::string& needle,
               std::optional<std::size_t> column_offset = std::nullopt) {
  const std::size_t pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  const std::size_t line_start = text.rfind('\n', pos) + 1;  // npos + 1 == 0 on the first line
  const auto line =
      1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n');
  std::string out = kSource + ":" + std::to_string(line) + ":";
  if (column_offset) out += std::to_string(pos - line_start + *column_offset + 1) + ":";
  return out;
}

/// The problems reported for `text`; fails the test if it loads.
std::vector<std::string> problemsOf(const std::string& text) {
  try {
    parseVehicleText(text, kSource);
  } catch (const VehicleFileError& e) {
    return e.problems();
  }
  ADD_FAILURE() << "the file loaded without problems";
  return {};
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& line : lines) out += "  " + line + "\n";
  return out;
}

/// Some problem line contains every one of `parts`.
::testing::AssertionResult hasProblem(const std::vector<std::string>& problems,
                                      std::initializer_list<std::string> parts) {
  for (const auto& line : problems) {
    bool all = true;
    for (const auto& part : parts) all = all && line.find(part) != std::string::npos;
    if (all) return ::testing::AssertionSuccess();
  }
  std::string wanted;
  for (const auto& part : parts) wanted += " [" + part + "]";
  return ::testing::AssertionFailure() << "no problem contains" << wanted << "; got:\n"
                                       << joined(problems);
}

/// Exactly one problem, containing all of `parts`.
void expectSingleProblem(const std::string& text, std::initializer_list<std::string> parts) {
  const auto problems = problemsOf(text);
  EXPECT_EQ(problems.size(), 1u) << joined(problems);
  EXPECT_TRUE(hasProblem(problems, parts));
}

void expectVec(const Vec3& actual, const Vec3& expected, double tolerance = 1e-15) {
  EXPECT_LE((actual - expected).norm(), tolerance)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

/// Every number in a spec, named, so two specs can be compared completely.
std::vector<std::pair<std::string, double>> flatten(const VehicleSpec& s) {
  std::vector<std::pair<std::string, double>> out;
  const auto add = [&](const std::string& name, double v) { out.emplace_back(name, v); };
  const auto addVec = [&](const std::string& name, const Vec3& v) {
    for (int i = 0; i < 3; ++i) add(name + "[" + std::to_string(i) + "]", v[i]);
  };
  const auto addBody = [&](const std::string& name, const RigidBodySpec& b) {
    add(name + ".mass", b.mass);
    addVec(name + ".cg", b.cg);
    for (int i = 0; i < 9; ++i) add(name + ".inertia" + std::to_string(i), b.inertia(i / 3, i % 3));
  };
  const auto addOptional = [&](const std::string& name, const std::optional<double>& v) {
    add(name + ".given", v ? 1.0 : 0.0);
    add(name, v.value_or(0.0));
  };
  const auto addStop = [&](const std::string& p, const std::optional<TravelStopSpec>& stop) {
    add(p + ".given", stop ? 1.0 : 0.0);
    if (!stop) return;
    add(p + ".gap", stop->gap);
    add(p + ".damping", stop->damping);
    for (std::size_t i = 0; i < stop->compression.size(); ++i)
      add(p + ".point" + std::to_string(i), stop->compression[i]);
    for (std::size_t i = 0; i < stop->force.size(); ++i)
      add(p + ".force" + std::to_string(i), stop->force[i]);
  };
  const auto addStops = [&](const std::string& axle, const SuspensionStopsSpec& stops) {
    addStop(axle + ".stops.bump", stops.bump);
    addStop(axle + ".stops.rebound", stops.rebound);
  };
  for (const Side side : kBothSides) {
    const std::string sn(sideName(side));
    const auto& f = s.front.corner(side);
    for (std::size_t i = 0; i < f.points.size(); ++i) {
      addVec("front." + sn + "." + std::string(kFrontPointNames[i]), f.points[i]);
    }
    add("front." + sn + ".toe", f.alignment.toe);
    add("front." + sn + ".camber", f.alignment.camber);
    addOptional("front." + sn + ".tie_rod_length", f.tie_rod_length);
    const auto& r = s.rear.corner(side);
    for (std::size_t i = 0; i < r.points.size(); ++i) {
      addVec("rear." + sn + "." + std::string(kRearPointNames[i]), r.points[i]);
    }
    add("rear." + sn + ".toe", r.alignment.toe);
    add("rear." + sn + ".camber", r.alignment.camber);
    addOptional("rear." + sn + ".lower_link_length", r.lower_link_length);
    addOptional("rear." + sn + ".upper_link_length", r.upper_link_length);
    const std::size_t k = sideIndex(side);
    addBody("lca." + sn, s.masses.lca[k]);
    addBody("uca." + sn, s.masses.uca[k]);
    addBody("knuckle." + sn, s.masses.knuckle[k]);
  }
  add("front.lca_rotation_range", s.front.lca_rotation_range);
  add("front.spring", s.front.spring.stiffness);
  add("front.damper", s.front.damper.damping);
  add("front.arb", s.front.anti_roll_bar.stiffness);
  addStops("front", s.front.stops);
  add("rear.spring", s.rear.spring.stiffness);
  add("rear.damper", s.rear.damper.damping);
  addStops("rear", s.rear.stops);
  add("steering.rack_travel", s.steering.rack_travel);
  add("steering.rack_pinion_gain", s.steering.rack_pinion_gain);
  add("steering.rack_mass", s.steering.rack_mass);
  add("steering.pinion_polar_inertia", s.steering.pinion_polar_inertia);
  add("steering.column.given", s.steering.column ? 1.0 : 0.0);
  if (s.steering.column) {
    const SteeringColumnSpec& c = *s.steering.column;
    add("steering.column.steering_wheel_inertia", c.steering_wheel_inertia);
    add("steering.column.torsion_bar_stiffness", c.torsion_bar_stiffness);
    add("steering.column.torsion_bar_damping", c.torsion_bar_damping);
    add("steering.column.rack_friction", c.rack_friction);
    add("steering.column.power_assist_gain", c.power_assist_gain);
  }
  addStop("steering.rack_end_stop", s.steering.rack_end_stop);
  addBody("chassis", s.masses.chassis);
  addBody("rear_axle", s.masses.rear_axle);
  for (const auto& [name, w] : {std::pair("front_wheel", s.masses.front_wheel),
                                std::pair("rear_wheel", s.masses.rear_wheel)}) {
    add(std::string(name) + ".mass", w.mass);
    add(std::string(name) + ".spin", w.spin_inertia);
    add(std::string(name) + ".transverse", w.transverse_inertia);
  }
  for (const auto& [name, t] :
       {std::pair("front", s.tyres.front), std::pair("rear", s.tyres.rear)}) {
    const std::string p = std::string("tyres.") + name;
    add(p + ".unloaded_radius", t.unloaded_radius);
    add(p + ".vertical_stiffness", t.vertical_stiffness);
    add(p + ".vertical_damping", t.vertical_damping);
    add(p + ".nominal_load", t.nominal_load);
    add(p + ".cornering_stiffness", t.cornering_stiffness);
    add(p + ".friction_coefficient", t.friction_coefficient);
    add(p + ".camber_stiffness", t.camber_stiffness);
    add(p + ".pneumatic_trail", t.pneumatic_trail);
    add(p + ".rolling_resistance", t.rolling_resistance);
    add(p + ".longitudinal_stiffness", t.longitudinal_stiffness);
    add(p + ".longitudinal_relaxation_length", t.longitudinal_relaxation_length.value_or(-1.0));
  }
  add("brakes.given", s.brakes ? 1.0 : 0.0);
  if (s.brakes) {
    add("brakes.front_max_torque", s.brakes->front_max_torque);
    add("brakes.rear_max_torque", s.brakes->rear_max_torque);
  }
  return out;
}

// ---- the reference car ----------------------------------------------------------------

TEST(VehicleFile, ReferenceLoadsInSI) {
  const VehicleSpec spec = loadVehicleFile(kVehicles + "reference.yaml");
  EXPECT_EQ(spec.name, "steercal reference mid-size car");
  EXPECT_TRUE(validateVehicle(spec).empty());

  const FrontCornerSpec& left = spec.front.corner(Side::Left);
  expectVec(left[FrontPoint::LCA_U], {0.013, 0.737, -0.145});
  expectVec(left[FrontPoint::TIEROD_C], {-0.150, 0.380, -0.048});
  EXPECT_DOUBLE_EQ(left.alignment.camber, 0.8 * kRadiansPerDegree);
  EXPECT_EQ(left.alignment.toe, 0.0);
  EXPECT_FALSE(left.tie_rod_length.has_value());
  EXPECT_DOUBLE_EQ(spec.front.lca_rotation_range, 12.0 * kRadiansPerDegree);
  EXPECT_EQ(spec.front.spring.stiffness, 46000.0);
  EXPECT_EQ(spec.front.anti_roll_bar.stiffness, 1800.0);
  ASSERT_TRUE(spec.front.stops.bump && spec.front.stops.rebound && spec.rear.stops.bump);
  EXPECT_EQ(spec.front.stops.bump->gap, 0.070);
  EXPECT_EQ(spec.front.stops.rebound->gap, 0.080);
  EXPECT_EQ(spec.front.stops.bump->compression, (std::vector<double>{0.0, 0.010, 0.020}));
  EXPECT_EQ(spec.front.stops.bump->force, (std::vector<double>{0.0, 2500.0, 10000.0}));
  EXPECT_EQ(spec.rear.stops.bump->damping, 1000.0);
  EXPECT_EQ(spec.steering.rack_pinion_gain, 0.008);

  expectVec(spec.rear.corner(Side::Left)[RearPoint::UPPER_LINK_A], {-2.62, 0.20, 0.10});
  EXPECT_EQ(spec.rear.damper.damping, 3200.0);

  const RigidBodySpec& chassis = spec.masses.chassis;
  EXPECT_EQ(chassis.mass, 1280.0);
  expectVec(chassis.cg, {-1.20, 0.0, 0.25});
  EXPECT_TRUE(
      chassis.inertia.isApprox(Eigen::Vector3d(480, 1950, 2150).asDiagonal().toDenseMatrix()));
  EXPECT_EQ(spec.masses.rear_wheel.transverse_inertia, 0.55);
  EXPECT_EQ(spec.tyres.front.cornering_stiffness, 60000.0);
  EXPECT_EQ(spec.tyres.rear.rolling_resistance, 0.012);
}

TEST(VehicleFile, RightSideIsTheMirror) {
  const VehicleSpec spec = loadVehicleFile(kVehicles + "reference.yaml");
  const auto& fl = spec.front.corner(Side::Left);
  const auto& fr = spec.front.corner(Side::Right);
  for (std::size_t i = 0; i < fl.points.size(); ++i) {
    expectVec(fr.points[i], mirrorY(fl.points[i]), 0.0);
  }
  EXPECT_EQ(fr.alignment.camber, fl.alignment.camber);  // positive away from the car on both sides
  const auto& rl = spec.rear.corner(Side::Left);
  const auto& rr = spec.rear.corner(Side::Right);
  for (std::size_t i = 0; i < rl.points.size(); ++i) {
    expectVec(rr.points[i], mirrorY(rl.points[i]), 0.0);
  }
  expectVec(spec.masses.lca[1].cg, {-0.02, -0.52, -0.11});
  EXPECT_EQ(spec.masses.knuckle[1].inertia, mirrorY(spec.masses.knuckle[0].inertia));
}

TEST(VehicleFile, MillimetreFileGivesTheSameSpec) {
  const auto metres = flatten(loadVehicleFile(kVehicles + "reference.yaml"));
  const auto millimetres = flatten(loadVehicleFile(kVehicles + "reference_mm.yaml"));
  ASSERT_EQ(metres.size(), millimetres.size());
  for (std::size_t i = 0; i < metres.size(); ++i) {
    EXPECT_NEAR(millimetres[i].second, metres[i].second, 1e-12) << metres[i].first;
  }
}

TEST(VehicleFile, ProductsOfInertiaAreMirrored) {
  const auto spec =
      parseVehicleText(edited("inertia: {ixx: 0.05, iyy: 0.03, izz: 0.07}",
                              "inertia: {ixx: 0.05, iyy: 0.03, izz: 0.07, ixy: 0.004, ixz: 0.002}"),
                       kSource);
  EXPECT_EQ(spec.masses.lca[0].inertia(0, 1), 0.004);
  EXPECT_EQ(spec.masses.lca[0].inertia(1, 0), 0.004);
  EXPECT_EQ(spec.masses.lca[1].inertia(0, 1), -0.004);
  EXPECT_EQ(spec.masses.lca[1].inertia(0, 2), 0.002);
}

TEST(VehicleFile, ExplicitRightSideOverridesTheMirror) {
  const std::string text = edited("  lca_rotation_range_deg: 12\n",
                                  "  lca_rotation_range_deg: 12\n"
                                  "  hardpoints_right:\n"
                                  "    LCA_U: [0.015, -0.740, -0.143]\n"
                                  "  alignment_right: {camber_deg: 1.1}\n"
                                  "  tie_rod_length_right: 0.3128402\n");
  const VehicleSpec spec = parseVehicleText(text, kSource);
  const auto& left = spec.front.corner(Side::Left);
  const auto& right = spec.front.corner(Side::Right);
  expectVec(left[FrontPoint::LCA_U], {0.013, 0.737, -0.145});
  expectVec(right[FrontPoint::LCA_U], {0.015, -0.740, -0.143});
  expectVec(right[FrontPoint::UCA_U], mirrorY(left[FrontPoint::UCA_U]), 0.0);
  EXPECT_DOUBLE_EQ(right.alignment.camber, 1.1 * kRadiansPerDegree);
  EXPECT_EQ(right.alignment.toe, left.alignment.toe);
  EXPECT_FALSE(left.tie_rod_length.has_value());
  ASSERT_TRUE(right.tie_rod_length.has_value());
  EXPECT_EQ(*right.tie_rod_length, 0.3128402);
}

TEST(ValidateVehicle, RightSideOnlyProblemsOfABuiltSpec) {
  VehicleSpec spec = loadVehicleFile(kVehicles + "reference.yaml");
  spec.masses.lca[sideIndex(Side::Right)].mass = -1.0;
  spec.front.corners[sideIndex(Side::Right)].alignment.toe = 11.0 * kRadiansPerDegree;
  const auto problems = validateVehicle(spec);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].field, "front.alignment_right.toe_deg");
  EXPECT_EQ(problems[0].value, "11.00 deg");
  EXPECT_EQ(problems[1].field, "bodies.lca.mass (right side)");
  EXPECT_EQ(problems[1].value, "-1 kg");
}

// A built spec's stops are checked as a file's are, an empty table included.
TEST(ValidateVehicle, StopsOfABuiltSpec) {
  VehicleSpec spec = loadVehicleFile(kVehicles + "reference.yaml");
  spec.front.stops.bump->compression.clear();
  spec.rear.stops.rebound->force = {0.0, 3000.0, 2000.0};
  const auto problems = validateVehicle(spec);
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0].field, "front.stops.bump.compression");
  EXPECT_EQ(problems[0].rule, "a table of two or more points");
  EXPECT_EQ(problems[1].field, "rear.stops.rebound.force[2]");
  EXPECT_EQ(problems[1].value, "2000 N");
}

// ---- malformed files ------------------------------------------------------------------

TEST(VehicleFileErrors, MissingFieldPointsAtItsParent) {
  const std::string text = edited("  rack_mass: 3.0                      # kg\n", "");
  expectSingleProblem(text, {at(text, "steering:"),
                             "steering.rack_mass: got nothing (key missing); "
                             "expected a number in kg"});
}

TEST(VehicleFileErrors, StringWhereANumberIsExpected) {
  const std::string text = edited("rack_travel: 0.0745", "rack_travel: long");
  expectSingleProblem(
      text, {at(text, "rack_travel"), "steering.rack_travel", "got long", "a number in m"});
  expectSingleProblem(edited("rack_travel: 0.0745", "rack_travel: \"0.0745\""),
                      {"steering.rack_travel", "got \"0.0745\"", "a number in m"});
}

TEST(VehicleFileErrors, TwoElementPoint) {
  const std::string text = edited("LCA_U:    [ 0.013, 0.737, -0.145]", "LCA_U:    [0.013, 0.737]");
  expectSingleProblem(text, {at(text, "LCA_U"), "front.hardpoints.LCA_U", "got [0.013, 0.737]",
                             "expected a point [x, y, z] in m"});
}

TEST(VehicleFileErrors, NaNAndInfinity) {
  expectSingleProblem(edited("mass: 2.5,", "mass: .nan,"),
                      {"bodies.uca.mass", "got .nan", "a finite number in kg"});
  expectSingleProblem(
      edited("SPINDLE:  [ 0.000, 0.768,  0.000]", "SPINDLE:  [ 0.000, 0.768, -.inf]"),
      {"front.hardpoints.SPINDLE", "got z = -.inf", "a finite number in m"});
  expectSingleProblem(edited("stiffness: 32000", "stiffness: 1e999"),
                      {"rear.spring.stiffness", "got 1e999", "finite"});
}

TEST(VehicleFileErrors, NegativeMassIsReportedOnce) {
  // The right knuckle is mirrored from the left, so the problem is the left one only.
  const std::string text = edited("mass: 14,", "mass: -14,");
  expectSingleProblem(text, {at(text, "mass: -14"),
                             "bodies.knuckle.mass: got -14 kg; expected from 0.01 kg to 1000 kg"});
}

// Values no road vehicle has are refused with the range and its reason; simulate used to
// fail on NaN instead.
TEST(VehicleFileErrors, ValuesOutsideTheirPlausibleRangeAreRefusedWithTheReason) {
  const std::string heavy = edited("mass: 1280,", "mass: 1e300,");
  expectSingleProblem(heavy, {at(heavy, "mass: 1e300"), "bodies.chassis.mass: got 1e+300 kg",
                              "expected from 20 kg to 100000 kg", "heavy truck"});
  const std::string stiff = edited("spring: {stiffness: 46000}", "spring: {stiffness: 1e308}");
  expectSingleProblem(stiff, {"front.spring.stiffness: got 1e+308 N/m",
                              "expected from 100 N/m to 1e+07 N/m", "rigid link"});
  // A gain typed in mm/rad.
  const std::string gain = edited("rack_pinion_gain: 0.008", "rack_pinion_gain: 8");
  expectSingleProblem(gain, {"steering.rack_pinion_gain: got 8 m/rad",
                             "from 0.001 m/rad to 0.1 m/rad", "per radian of pinion"});
  // A knuckle of 14 kg with 1e4 kg·m² would have its mass 27 m from its centre.
  const std::string wide = edited("inertia: {ixx: 0.08, iyy: 0.06, izz: 0.07}",
                                  "inertia: {ixx: 1e4, iyy: 1e4, izz: 1e4}");
  expectSingleProblem(wide, {"bodies.knuckle.inertia", "radii of gyration 26.7", "to 10 m"});
}

// A point at 1e200 m is named with its own value, not reported as -nan on another point.
TEST(VehicleFileErrors, APointFarFromTheCarIsNamedWithItsValue) {
  const std::string text =
      edited("UCA_B:    [-0.105, 0.435,  0.196]", "UCA_B:    [1e200, 0.435,  0.196]");
  const auto problems = problemsOf(text);
  EXPECT_EQ(problems.size(), 1u) << joined(problems);
  EXPECT_TRUE(hasProblem(problems,
                         {at(text, "UCA_B"), "front.hardpoints.UCA_B: got (1e+200, 0.435, 0.196) m",
                          "within 50 m of the chassis origin"}));
  EXPECT_EQ(joined(problems).find("nan"), std::string::npos);
}

// A right-side point typed into the left corner used to pass, with a kingpin inclination of
// -78 deg and a scrub radius of 2.2 m.
TEST(VehicleFileErrors, AHardpointOfTheOtherSideIsRefused) {
  const std::string ball =
      edited("LCA_U:    [ 0.013, 0.737, -0.145]", "LCA_U:    [ 0.013, -0.737, -0.145]");
  EXPECT_TRUE(hasProblem(problemsOf(ball), {at(ball, "LCA_U"), "front.hardpoints.LCA_U",
                                            "a point on its own side of the car"}));
  const std::string spindle =
      edited("SPINDLE:  [ 0.000, 0.768,  0.000]", "SPINDLE:  [ 0.000, -0.768,  0.000]");
  expectSingleProblem(spindle, {"front.hardpoints.SPINDLE", "on its own side"});
  const std::string rear =
      edited("LOWER_LINK_A: [-2.70, 0.55, -0.12]", "LOWER_LINK_A: [-2.70, -0.55, -0.12]");
  expectSingleProblem(rear, {"rear.hardpoints.LOWER_LINK_A", "on its own side"});
}

// The tie rod's inner point on the kingpin axis: the rack cannot turn the knuckle about it.
TEST(VehicleFileErrors, ATieRodOnTheKingpinAxisIsRefused) {
  // LCA_U + 3 (UCA_U - LCA_U), inboard of TIEROD_U.
  const std::string text =
      edited("TIEROD_C: [-0.150, 0.380, -0.048]", "TIEROD_C: [-0.101, 0.566, 0.776]");
  EXPECT_TRUE(hasProblem(problemsOf(text),
                         {"front.hardpoints.TIEROD_U", "not aligned with the steering arm"}));
}

// A tie rod that assembles but barely steers: the rack's travel turns the wheel less than 5 deg.
TEST(VehicleFileErrors, ARackThatBarelySteersIsRefused) {
  const std::string text =
      edited("TIEROD_C: [-0.150, 0.380, -0.048]", "TIEROD_C: [-0.2699, 0.6772, 0.2880]");
  expectSingleProblem(text, {"front.hardpoints.TIEROD_C", "rad/m",
                             "over the rack's travel of 0.0745 m", "at least 5 deg"});
}

TEST(VehicleFileErrors, InertiaNotPositiveDefinite) {
  expectSingleProblem(
      edited("{ixx: 0.05, iyy: 0.03, izz: 0.07}", "{ixx: 0.05, iyy: 0.03, izz: 0.07, ixy: 0.1}"),
      {"bodies.lca.inertia", "principal moments", "positive-definite"});
}

TEST(VehicleFileErrors, InertiaBreaksTriangleInequality) {
  expectSingleProblem(
      edited("{ixx: 0.02, iyy: 0.01, izz: 0.02}", "{ixx: 0.02, iyy: 0.01, izz: 0.05}"),
      {"bodies.uca.inertia", "(0.01, 0.02, 0.05)", "triangle inequality"});
  expectSingleProblem(edited("spin_inertia: 1.0, transverse_inertia: 0.6",
                             "spin_inertia: 1.0, transverse_inertia: 0.4"),
                      {"bodies.front_wheel.transverse_inertia", "triangle inequality"});
}

TEST(VehicleFileErrors, CoincidentLcaAxisPoints) {
  const std::string text =
      edited("LCA_B:    [-0.251, 0.320, -0.080]", "LCA_B:    [ 0.148, 0.320, -0.094]");
  expectSingleProblem(text, {at(text, "LCA_B"), "front.hardpoints.LCA_B", "0.0000 m from LCA_F",
                             "coincident", "LCA axis"});
}

TEST(VehicleFileErrors, BallJointOnItsArmAxis) {
  // Midway between UCA_F and UCA_B, which are level in y: the ball joint is on the arm's
  // axis, and not outboard of its pivots either.
  const std::string text =
      edited("UCA_U:    [-0.025, 0.680,  0.162]", "UCA_U:    [0.0085, 0.435, 0.213]");
  const auto problems = problemsOf(text);
  EXPECT_TRUE(
      hasProblem(problems, {at(text, "UCA_U"), "front.hardpoints.UCA_U", "UCA axis", "collinear"}));
  EXPECT_TRUE(hasProblem(problems, {"front.hardpoints.UCA_U", "expected outboard of UCA_F"}));
}

TEST(VehicleFileErrors, TieRodLengthThatCannotReach) {
  const std::string text = edited("  lca_rotation_range_deg: 12\n",
                                  "  lca_rotation_range_deg: 12\n  tie_rod_length: 0.35\n");
  expectSingleProblem(text, {at(text, "tie_rod_length: 0.35"), "front.tie_rod_length: got 0.3500 m",
                             "|TIEROD_U - TIEROD_C| = 0.3128 m", "cannot reach at design"});
}

// A tie rod lying along the steering arm (seen along the kingpin) is at a dead point: it
// cannot steer the wheel, and the solver could not tell the two assemblies apart.
TEST(VehicleFileErrors, TieRodAtADeadPointAtDesign) {
  const std::string text =
      edited("TIEROD_C: [-0.150, 0.380, -0.048]", "TIEROD_C: [-0.3802, 0.6176, -0.0538]");
  const auto problems = problemsOf(text);
  EXPECT_EQ(problems.size(), 1u);
  EXPECT_TRUE(
      hasProblem(problems, {"front.hardpoints.TIEROD_U", "not aligned with the steering arm"}))
      << joined(problems);
}

// LCA_U almost straight above the LCA axis: it would pass its highest point within the
// rotation range, so the wheel height no longer fixes the LCA angle.
TEST(VehicleFileErrors, WheelHeightMustMapOneToOneOntoTheLcaAngle) {
  const std::string text =
      edited("  lca_rotation_range_deg: 12\n", "  lca_rotation_range_deg: 45\n");
  const auto problems = problemsOf(
      edited(text, "LCA_U:    [ 0.013, 0.737, -0.145]", "LCA_U:    [ 0.013, 0.400, 0.250]"));
  EXPECT_TRUE(hasProblem(problems, {"front.hardpoints.LCA_U", "monotonically"}))
      << joined(problems);
}

TEST(VehicleFileErrors, RightSideOnlyProblemNamesTheRightKey) {
  const std::string text = edited("  lca_rotation_range_deg: 12\n",
                                  "  lca_rotation_range_deg: 12\n"
                                  "  hardpoints_right:\n"
                                  "    LCA_B: [0.148, -0.320, -0.094]\n");
  expectSingleProblem(text,
                      {at(text, "LCA_B: [0.148"), "front.hardpoints_right.LCA_B", "coincident"});
}

TEST(VehicleFileErrors, UnknownKeySuggestsTheNearestOne) {
  const std::string text = edited("UCA_F:", "UCA_FF:");
  const auto problems = problemsOf(text);
  EXPECT_EQ(problems.size(), 2u) << joined(problems);
  EXPECT_TRUE(hasProblem(problems, {at(text, "UCA_FF"), "front.hardpoints.UCA_FF", "unknown key",
                                    "did you mean UCA_F?"}));
  EXPECT_TRUE(hasProblem(problems, {"front.hardpoints.UCA_F: got nothing (key missing)"}));

  expectSingleProblem(
      edited("spring: {stiffness: 46000}", "spring: {stiffness: 46000, stifness: 1}"),
      {"front.spring.stifness", "did you mean stiffness?"});
  expectSingleProblem(
      edited("rack_mass: 3.0", "rack_mass: 3.0\n  colour: red"),
      {"steering.colour", "unknown key", "one of the keys of steering: rack_travel"});
}

TEST(VehicleFileErrors, DuplicateKey) {
  expectSingleProblem(edited("rack_mass: 3.0", "rack_mass: 3.0\n  rack_mass: 4.0"),
                      {"steering.rack_mass", "duplicate key"});
}

TEST(VehicleFileErrors, BadSchema) {
  expectSingleProblem(edited("schema: steercal.vehicle/1", "schema: steercal.vehicle/2"),
                      {at(referenceText(), "schema:"),
                       "schema: got steercal.vehicle/2; expected steercal.vehicle/1"});
}

TEST(VehicleFileErrors, BadHardpointUnit) {
  // Only the unit is reported: with the unit wrong, every point is suspect.
  expectSingleProblem(edited("hardpoint_unit: m", "hardpoint_unit: in"),
                      {"hardpoint_unit: got in; expected m or mm"});
}

TEST(VehicleFileErrors, LcaRotationRangeOutOfBounds) {
  expectSingleProblem(edited("lca_rotation_range_deg: 12", "lca_rotation_range_deg: 50"),
                      {"front.lca_rotation_range_deg: got 50.00 deg", "at most 45 deg"});
}

TEST(VehicleFileErrors, YamlSyntaxErrorGivesTheLine) {
  const std::string text =
      edited("LCA_U:    [ 0.013, 0.737, -0.145]", "LCA_U:    [ 0.013, 0.737, -0.145]]");
  const auto problems = problemsOf(text);
  ASSERT_EQ(problems.size(), 1u) << joined(problems);
  EXPECT_TRUE(
      hasProblem(problems, {at(text, "LCA_U"), "YAML syntax", "expected well-formed YAML"}));
}

TEST(VehicleFileErrors, EveryProblemIsReported) {
  const std::string text =
      edited(edited("rack_travel: 0.0745", "rack_travel: long"), "mass: 14,", "mass: -14,");
  try {
    parseVehicleText(text, kSource);
    FAIL() << "loaded";
  } catch (const VehicleFileError& e) {
    ASSERT_EQ(e.problems().size(), 2u) << e.what();
    // In file order, and each with the format FILE:LINE:COL: FIELD: got VALUE; expected RULE.
    EXPECT_EQ(e.problems()[0], at(text, "rack_travel: long", 13) +
                                   " steering.rack_travel: got long; expected a number in m");
    EXPECT_TRUE(hasProblem({e.problems()[1]}, {at(text, "mass: -14"), "bodies.knuckle.mass"}));
    const std::string what = e.what();
    EXPECT_EQ(what.substr(0, what.find('\n')), "vehicle file ref.yaml: 2 problem(s):");
    EXPECT_NE(what.find(e.problems()[0]), std::string::npos);
    EXPECT_NE(what.find(e.problems()[1]), std::string::npos);
    EXPECT_EQ(e.file(), kSource);
  }
}

TEST(VehicleFileErrors, SecondDocumentIsRefused) {
  const std::string text = referenceText() + "---\nschema: steercal.vehicle/1\n";
  const auto second = 2 + std::count(referenceText().begin(), referenceText().end(), '\n');
  expectSingleProblem(text, {kSource + ":" + std::to_string(second) +
                             ":1: document 2: got a second "
                             "YAML document; expected one document per file"});
}

TEST(VehicleFileErrors, QuotedNumberIsAString) {
  expectSingleProblem(edited("mass: 14,", "mass: \"14\","),
                      {at(edited("mass: 14,", "mass: \"14\","), "mass: \"14\""),
                       "bodies.knuckle.mass", "got \"14\"; expected a number in kg"});
}

TEST(VehicleFileErrors, MissingFileNamesThePath) {
  const std::string path = "/nonexistent/steercal/car.yaml";
  try {
    loadVehicleFile(path);
    FAIL() << "loaded";
  } catch (const VehicleFileError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file or directory"), std::string::npos)
        << e.what();
  }
}

// A "billion laughs" file: nine levels of aliases, each a sequence of nine of the level
// below, so the value stands for 9^9 scalars. yaml-cpp shares the aliased nodes; the error
// message must not walk them all (it used to take minutes).
TEST(VehicleFileErrors, AnAliasBombIsReportedWithoutWalkingIt) {
  std::string bomb = "bomb_0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int level = 1; level < 9; ++level) {
    const std::string below = "*l" + std::to_string(level - 1);
    bomb += "bomb_" + std::to_string(level) + ": &l" + std::to_string(level) + " [" + below;
    for (int k = 1; k < 9; ++k) bomb += ", " + below;
    bomb += "]\n";
  }
  std::string anchors = "x_aliases:\n";  // first: an alias needs its anchor above it
  for (std::size_t start = 0, end; (end = bomb.find('\n', start)) != std::string::npos;
       start = end + 1)
    anchors += "  " + bomb.substr(start, end - start + 1);
  const std::string text = anchors + edited("rack_travel: 0.0745", "rack_travel: *l8");
  try {
    parseVehicleText(text, "bomb.yaml");
    FAIL() << "loaded";
  } catch (const VehicleFileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("steering.rack_travel: got [[[[[[[[[lol, lol"), std::string::npos) << what;
    EXPECT_NE(what.find("..."), std::string::npos) << what;
  }
}

TEST(VehicleFileErrors, AnEndlessDeviceIsRefusedAfterTheTextLimit) {
  try {
    loadVehicleFile("/dev/zero");
    FAIL() << "loaded";
  } catch (const VehicleFileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/dev/zero"), std::string::npos) << what;
    EXPECT_NE(what.find("more than the " + std::to_string(kMaxTextInputBytes) + " bytes"),
              std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace steercal

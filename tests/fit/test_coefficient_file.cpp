// Coefficient files: bit-for-bit round trips, and clear errors for malformed files.

#include <gtest/gtest.h>
#include <unistd.h>

#include <numbers>

#include "reference_car.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/common/units.hpp"
#include "steercal/fit/coefficient_file.hpp"

namespace steercal::fit {
namespace {

/// A fit to the reference car's right wheel: of γ in the road frame, or of a wheel-centre
/// coordinate (Model 4k's path) in the chassis frame at zero roll.
CoefficientFile fittedFile(Form form, FormDegrees degrees = {}, Target target = Target::Gamma) {
  static const SweepResult sweep =
      runSweep(testing::referenceCar(), {{-0.0745, 0.0745, 11},
                                         {-0.08, 0.08, 9},
                                         {-6 * kRadiansPerDegree, 6 * kRadiansPerDegree, 5}});
  FitOptions options;
  options.form = form;
  options.degrees = degrees;
  const Frame frame = isAngle(target) ? Frame::Road : Frame::Chassis;
  const FitResult fit = fitSteeringFunction(
      samplesFromSweep(sweep, Side::Right, target, frame, form == Form::Eq19 || !isAngle(target)),
      options);
  CoefficientFile file;
  file.function = fit.function;
  file.frame = frame;
  if (form == Form::Eq19) {
    file.function.correction().c = {0.1, -0.002, 3e-5, -1e-7};
    file.function.correction().speeds = Range{80.0 / 3.6, 140.0 / 3.6};
  }
  file.target = target;
  file.side = Side::Right;
  file.statistics = fit.statistics;
  file.scaling = fit.scaling;
  file.provenance = {"out/sweep.csv", "data/vehicles/reference.yaml", std::string(64, 'a'), "0.1.0",
                     sweep.grid};
  return file;
}

TEST(CoefficientFile, Eq20WithATunedCorrectionRoundTrips) {
  CoefficientFile file = fittedFile(Form::Eq20, {}, Target::Delta);
  const std::string plain = coefficientFileText(file);
  EXPECT_EQ(plain.find("\"correction\""), std::string::npos);  // none until tuning gives one
  file.function.correction().c = {-0.75, 0.0, 0.0, 0.0};
  const std::string text = coefficientFileText(file);
  EXPECT_NE(text.find("\"correction\""), std::string::npos);
  const CoefficientFile back = parseCoefficientFile(text, "mem.json");
  EXPECT_EQ(back.function.correction().c, file.function.correction().c);
  EXPECT_EQ(back.function.value(0.01, 0.02, 0.03), file.function.value(0.01, 0.02, 0.03));
  EXPECT_EQ(coefficientFileText(back), text);
}

TEST(CoefficientFile, VehicleParametersRoundTripAndAreChecked) {
  CoefficientFile file = fittedFile(Form::Eq20);
  file.front_anti_roll_bar_stiffness = 3150.5;
  const std::string text = coefficientFileText(file);
  EXPECT_NE(text.find("\"front_anti_roll_bar_Nm_per_rad\": 3150.5"), std::string::npos);
  const CoefficientFile back = parseCoefficientFile(text, "mem.json");
  EXPECT_EQ(back.front_anti_roll_bar_stiffness, file.front_anti_roll_bar_stiffness);
  EXPECT_EQ(coefficientFileText(back), text);
  std::string bad = text;
  bad.replace(bad.find("3150.5"), 6, "-1");
  try {
    parseCoefficientFile(bad, "bad.json");
    ADD_FAILURE() << "a negative anti-roll bar was accepted";
  } catch (const CoefficientFileError& e) {
    EXPECT_NE(std::string(e.what()).find("vehicle_parameters.front_anti_roll_bar_Nm_per_rad"),
              std::string::npos)
        << e.what();
  }
}

TEST(CoefficientFile, RoundTripsBitForBit) {
  for (auto [form, degrees] : {std::pair{Form::Eq19, FormDegrees{}},
                               {Form::Eq20, FormDegrees{}},
                               {Form::Eq20, FormDegrees{3, 3, 2}},
                               {Form::Poly, FormDegrees{2, 2, 1}}}) {
    const CoefficientFile file = fittedFile(form, degrees);
    const std::string text = coefficientFileText(file);
    const CoefficientFile back = parseCoefficientFile(text, "mem.json");
    EXPECT_EQ(coefficientFileText(back), text);
    EXPECT_EQ(back.function.coefficients(), file.function.coefficients());
    EXPECT_EQ(back.function.correction().c, file.function.correction().c);
    EXPECT_EQ(back.statistics.rms, file.statistics.rms);
    EXPECT_EQ(back.function.value(0.01, 0.02, 0.03, 20.0),
              file.function.value(0.01, 0.02, 0.03, 20.0));
  }
}

TEST(CoefficientFile, CalibrationRecordsRoundTripAndAreChecked) {
  CoefficientFile file = fittedFile(Form::Eq20);
  file.calibration.push_back({"tune",
                              "scale factors on the roll terms",
                              "data/vehicles/reference.yaml",
                              std::string(64, 'b'),
                              {"data/maneuvers/step-steer-100kph.yaml at 100 km/h"},
                              "weighted RMS",
                              0.25,
                              0.125,
                              {{"delta_p_1", 1.5}, {"gamma_q_2", 0.75}}});
  const std::string text = coefficientFileText(file);
  const CoefficientFile back = parseCoefficientFile(text, "mem.json");
  ASSERT_EQ(back.calibration.size(), 1u);
  EXPECT_EQ(back.calibration[0].step, "tune");
  EXPECT_EQ(back.calibration[0].objective_after, 0.125);
  EXPECT_EQ(back.calibration[0].parameters, file.calibration[0].parameters);
  EXPECT_EQ(coefficientFileText(back), text);
  std::string bad = text;
  bad.replace(bad.find("\"objective_after\": 0.125"), 24, "\"objective_after\": \"x\"");
  try {
    parseCoefficientFile(bad, "bad.json");
    ADD_FAILURE() << "accepted a non-numeric objective";
  } catch (const CoefficientFileError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration[0].objective_after"), std::string::npos)
        << e.what();
  }
}

TEST(CoefficientFile, WritesAtomicallyAndReadsBack) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("steercal_coeff_" + std::to_string(::getpid()) + ".json");
  const CoefficientFile file = fittedFile(Form::Eq20);
  writeCoefficientFile(file, path);
  EXPECT_EQ(coefficientFileText(readCoefficientFile(path)), coefficientFileText(file));
  EXPECT_EQ(readFileBytes(path), coefficientFileText(file));
}

/// The text of a valid eq20 file with one edit.
std::string edited(const std::string& from, const std::string& to) {
  std::string text = coefficientFileText(fittedFile(Form::Eq20));
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

void expectRejected(const std::string& text, std::initializer_list<std::string> parts) {
  try {
    parseCoefficientFile(text, "bad.json");
    ADD_FAILURE() << "the file was accepted";
  } catch (const CoefficientFileError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("bad.json"), std::string::npos) << message;
    for (const std::string& part : parts)
      EXPECT_NE(message.find(part), std::string::npos) << message << "\n  lacks: " << part;
  }
}

TEST(CoefficientFile, RejectsAnUnknownSchemaVersion) {
  expectRejected(edited("\"steercal.coefficients/1\"", "\"steercal.coefficients/2\""),
                 {"bad.json:2:3: schema: got \"steercal.coefficients/2\"",
                  "expected 'steercal.coefficients/1'"});
}

TEST(CoefficientFile, RejectsAMissingCoefficient) {
  std::string text = coefficientFileText(fittedFile(Form::Eq20));
  const auto start = text.rfind("{", text.find("\"name\": \"q12\""));
  const auto end = text.find("}", start) + 1;
  text.erase(start, end - start + 1);  // the object and its comma
  expectRejected(text, {"function.coefficients", "coefficient 'q12' (it is missing)"});
}

TEST(CoefficientFile, RejectsNaN) {
  // JSON has no NaN; writers emit null or a string for one.
  std::string text = coefficientFileText(fittedFile(Form::Eq20));
  const auto at = text.find("\"value\": ", text.find("\"name\": \"p21\"")) + 9;
  text.replace(at, text.find_first_of(",\n}", at) - at, "null");
  expectRejected(text, {"function.coefficients[7].value", "got null", "a finite number"});
}

// A value of 1e308 is finite, and used to steer a wheel to 153 deg mid-simulation.
TEST(CoefficientFile, RefusesCoefficientsWhoseAnglesNoWheelReaches) {
  for (const std::string value : {"1e308", "40"}) {
    std::string text = coefficientFileText(fittedFile(Form::Eq20));
    const auto at = text.find("\"value\": ", text.find("\"name\": \"p10\"")) + 9;
    text.replace(at, text.find_first_of(",\n}", at) - at, value);
    expectRejected(text, {"function.coefficients: got gamma = ", "deg at z = ",
                          "expected |gamma| <= 45 deg over the validity ranges",
                          "no road wheel leans that far"});
  }
  // Eq. 19's C_r(V), checked over the speeds it was fitted over.
  std::string text = coefficientFileText(fittedFile(Form::Eq19));
  const auto c = text.find("-0.002", text.find("\"c\": ["));
  text.replace(c, 6, "-1e4");
  expectRejected(text, {"function.correction.c: got C_r = ", "rad/m at V = 22.2",
                        "|C_r(V)| <= 100 rad/m over the fitted speeds"});
  // The fitted file itself is a car's, and passes.
  EXPECT_NO_THROW(parseCoefficientFile(coefficientFileText(fittedFile(Form::Eq20)), "good.json"));
}

TEST(CoefficientFile, AWheelCentreFileRoundTripsAndIsChecked) {
  // Model 4k's wheel path: a coordinate of the wheel centre, in metres, chassis frame.
  const std::string text =
      coefficientFileText(fittedFile(Form::Poly, {3, 3, 0}, Target::WheelCentreY));
  const CoefficientFile back = parseCoefficientFile(text, "c.json");
  EXPECT_EQ(coefficientFileText(back), text);
  EXPECT_EQ(back.target, Target::WheelCentreY);
  EXPECT_NE(text.find("m: the wheel centre's y coordinate"), std::string::npos);
  const auto replaced = [&text](const std::string& from, const std::string& to) {
    std::string out = text;
    const auto at = out.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return out.replace(at, from.size(), to);
  };
  // In the road frame it would not be Model 4k's chassis-frame path.
  expectRejected(replaced("\"frame\": \"chassis\"", "\"frame\": \"road\""),
                 {"function.frame: got \"road\"", "expected 'chassis' for wc_y"});
  // A coefficient that moves the wheel centre by metres is no suspension's.
  std::string far = text;
  const auto at = far.find("\"value\": ", far.find("\"name\": \"c_z1r0phi0\"")) + 9;
  far.replace(at, far.find_first_of(",\n}", at) - at, "100");
  expectRejected(far, {"function.coefficients: got wc_y = ",
                       "expected wc_y within 0.5 m of its design value"});
}

TEST(CoefficientFile, RejectsAValidityRangeWithoutZero) {
  std::string text = coefficientFileText(fittedFile(Form::Eq20));
  const auto at = text.find("\"z_m\": [") + 8;
  text.replace(at, text.find(',', at) - at, "0.01");
  expectRejected(text, {"validity.z_m", "a range that contains zero"});
}

TEST(CoefficientFile, RejectsWrongExponentsUnknownFormsAndBrokenJson) {
  expectRejected(edited("\"form\": \"eq20\"", "\"form\": \"eq21\""),
                 {"function.form", "\"eq21\"", "'eq19', 'eq20', 'poly'"});
  expectRejected(edited("\"name\": \"p00\"", "\"name\": \"x00\""),
                 {"function.coefficients[0].name", "a coefficient of eq20"});
  expectRejected(edited("{", "["), {"not valid JSON"});
  expectRejected(edited("\"side\": \"right\"", "\"side\": 3"), {"function.side", "got 3"});
}

TEST(CoefficientFile, RejectsOverflowingNumbersInconsistentDegreesAndBadProvenance) {
  std::string text = coefficientFileText(fittedFile(Form::Eq20));
  const auto at = text.find("\"value\": ") + 9;
  text.replace(at, text.find_first_of(",\n}", at) - at, "1e999");
  expectRejected(text, {"bad.json"});
  expectRejected(edited("\"z\": 3,\n      \"r\": 1", "\"z\": 7,\n      \"r\": 1"),
                 {"function.degrees", "the degrees of eq20"});
  expectRejected(edited(std::string(64, 'a'), "abc"),
                 {"source.vehicle_sha256", "64 lower-case hex digits"});
}

TEST(CoefficientFile, RefusesAnUnknownKeyNamingItAndTheNearKey) {
  const std::string text = edited("\"loss_scale_rad\":", "\"loss_scael_rad\":");
  expectRejected(text, {"fit.loss_scael_rad: got an unknown key; expected a key of fit; "
                        "did you mean loss_scale_rad?",
                        "fit.loss_scale_rad: got nothing (key missing)"});
  expectRejected(
      edited("\"tool\": {", "\"colour\": \"red\",\n  \"tool\": {"),
      {"bad.json:3:3: colour: got an unknown key; expected one of the keys of the top level: "
       "schema, tool, function"});
}

TEST(CoefficientFile, RefusesADuplicateKeyWithItsLine) {
  const std::string text = edited("\"schema\": \"steercal.coefficients/1\",",
                                  "\"schema\": \"steercal.coefficients/1\",\n  \"schema\": \"x\",");
  expectRejected(text, {"bad.json:3:3: schema: got a duplicate key; expected each key once"});
}

TEST(CoefficientFile, ReportsEveryProblemAtOnceInFileOrder) {
  std::string text = edited("\"side\": \"right\"", "\"side\": \"centre\"");
  // r_squared quoted, and an unknown key x after it on the same line.
  text.replace(text.find("\"r_squared\": "), 13, "\"r_squared\": \"0.5\", \"x\":");
  text.replace(text.find(std::string(64, 'a')), 64, "abc");
  try {
    parseCoefficientFile(text, "bad.json");
    ADD_FAILURE() << "accepted";
  } catch (const CoefficientFileError& e) {
    ASSERT_EQ(e.problems().size(), 4u) << e.what();
    EXPECT_NE(
        e.problems()[0].find("function.side: got \"centre\"; expected one of 'left', 'right'"),
        std::string::npos)
        << e.what();
    // A quoted number is a string.
    EXPECT_NE(e.problems()[1].find("fit.r_squared: got \"0.5\"; expected a finite number"),
              std::string::npos)
        << e.what();
    EXPECT_NE(e.problems()[2].find("fit.x: got an unknown key"), std::string::npos) << e.what();
    EXPECT_NE(
        e.problems()[3].find("source.vehicle_sha256: got \"abc\"; expected 64 lower-case hex"),
        std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).substr(0, 39), "coefficient file bad.json: 4 problem(s)");
  }
}

// 100,000 nested arrays used to overflow the stack; the reader stops at its depth limit.
TEST(CoefficientFile, RefusesNestingDeeperThanTheLimitWithoutOverflowingTheStack) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  expectRejected(edited("\"side\": \"right\"", "\"side\": " + deep),
                 {"function.side", "nested more than 64 deep", "at most 64 levels of nesting"});
  expectRejected(deep, {"bad.json:1:65: [0][0][0]", "nested more than 64 deep"});
}

TEST(CoefficientFile, MissingFileIsNamed) {
  EXPECT_THROW(readCoefficientFile("/nonexistent/x.json"), CoefficientFileError);
}

}  // namespace
}  // namespace steercal::fit

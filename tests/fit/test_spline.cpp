// The bspline form (docs/fit.md): derivatives against finite differences, continuity across
// knots, the mirror image, exact recovery of a cubic, agreement with the QR reference, the
// smoothing rows that decide knots no sample reaches, and its coefficient file.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "reference_car.hpp"
#include "steercal/fit/coefficient_file.hpp"
#include "steercal/fit/fit.hpp"

namespace steercal::fit {
namespace {

const SplineKnots kKnots{{-0.08, 0.08}, {-0.07, 0.075}, 5, 7, {}};

SteeringFunction randomSpline(unsigned seed, double magnitude = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-magnitude, magnitude);
  std::vector<double> c(kKnots.coefficientCount());
  for (double& x : c) x = u(rng);
  SteeringFunction f(kKnots, c);
  f.z_range = kKnots.z;
  f.r_range = kKnots.r;
  return f;
}

/// A cubic in z and in r, which a cubic B-spline on any knots represents exactly.
double cubic(double z, double r) {
  return 0.01 + 0.3 * z - 2.0 * z * z + 15.0 * z * z * z + 8.0 * r - 40.0 * r * r * z +
         300.0 * r * r * r + 500.0 * z * z * r;
}

std::vector<FitSample> gridSamples(double (*truth)(double, double), int nz, int nr) {
  std::vector<FitSample> samples;
  for (int i = 0; i < nz; ++i)
    for (int j = 0; j < nr; ++j) {
      const double z = -0.08 + 0.16 * i / (nz - 1), r = -0.07 + 0.145 * j / (nr - 1);
      samples.push_back({z, r, 0.0, truth(z, r), 1.0});
    }
  return samples;
}

TEST(Spline, GradientAndHessianMatchCentralDifferences) {
  const SteeringFunction f = randomSpline(3);
  const double h = 1e-6;
  // Inside, on a knot's neighbourhood, and beyond the span (the end pieces extend).
  for (auto [z, r] : {std::pair{0.013, -0.021}, {-0.0799, 0.0749}, {0.0321, 0.0}, {0.09, -0.08}}) {
    const ValueGradientHessian H = f.evaluateWithHessian(z, r, 0.0);
    const ValueAndGradient g = f.evaluate(z, r, 0.0);
    EXPECT_EQ(H.value, g.value);
    EXPECT_EQ(H.d_dz, g.d_dz);
    EXPECT_EQ(H.d_dr, g.d_dr);
    EXPECT_EQ(H.d_dphi, 0.0);
    const double scale = 1.0 + std::abs(H.value);
    EXPECT_NEAR(g.d_dz, (f.value(z + h, r, 0) - f.value(z - h, r, 0)) / (2 * h), 1e-5 * scale);
    EXPECT_NEAR(g.d_dr, (f.value(z, r + h, 0) - f.value(z, r - h, 0)) / (2 * h), 1e-5 * scale);
    const ValueAndGradient zp = f.evaluate(z + h, r, 0), zm = f.evaluate(z - h, r, 0);
    const ValueAndGradient rp = f.evaluate(z, r + h, 0), rm = f.evaluate(z, r - h, 0);
    EXPECT_NEAR(H.d_dz_dz, (zp.d_dz - zm.d_dz) / (2 * h), 1e-3 * (1 + std::abs(H.d_dz_dz)));
    EXPECT_NEAR(H.d_dz_dr, (rp.d_dz - rm.d_dz) / (2 * h), 1e-3 * (1 + std::abs(H.d_dz_dr)));
    EXPECT_NEAR(H.d_dr_dr, (rp.d_dr - rm.d_dr) / (2 * h), 1e-3 * (1 + std::abs(H.d_dr_dr)));
  }
}

TEST(Spline, ValueSlopeAndCurvatureAreContinuousAcrossEveryKnot) {
  const SteeringFunction f = randomSpline(5);
  const double hz = (kKnots.z.max - kKnots.z.min) / kKnots.z_intervals;
  const double eps = 1e-9;
  for (int k = 1; k < kKnots.z_intervals; ++k) {
    const double z = kKnots.z.min + k * hz;
    const ValueGradientHessian below = f.evaluateWithHessian(z - eps, 0.01, 0.0),
                               above = f.evaluateWithHessian(z + eps, 0.01, 0.0);
    EXPECT_NEAR(below.value, above.value, 1e-7) << "knot " << k;
    EXPECT_NEAR(below.d_dz, above.d_dz, 1e-5) << "knot " << k;
    // The third derivative jumps at a knot, so the curvature differs by O(eps·jump).
    EXPECT_NEAR(below.d_dz_dz, above.d_dz_dz, 1e-1) << "knot " << k;
  }
}

TEST(Spline, MirrorImageIsTheFunctionOfMinusR) {
  const SteeringFunction f = randomSpline(7);
  for (Target target : {Target::Delta, Target::Gamma, Target::WheelCentreY}) {
    const SteeringFunction m = mirroredAcrossCentreline(f, target);
    const double sign = target == Target::Gamma ? 1.0 : -1.0;
    EXPECT_EQ(m.r_range.min, -f.r_range.max);
    for (auto [z, r] : {std::pair{0.01, 0.02}, {-0.05, -0.069}, {0.079, 0.0}}) {
      EXPECT_NEAR(m.value(z, r, 0.0), sign * f.value(z, -r, 0.0), 1e-13);
      EXPECT_NEAR(m.evaluate(z, r, 0.0).d_dr, -sign * f.evaluate(z, -r, 0.0).d_dr, 1e-10);
    }
  }
}

TEST(Spline, FitRecoversACubicExactlyAndAgreesWithQr) {
  const std::vector<FitSample> samples = gridSamples(cubic, 9, 15);
  FitOptions options;
  options.form = Form::Spline;
  options.spline_intervals = {3, 5};
  options.smoothing = 0.0;
  const FitResult fit = fitSteeringFunction(samples, options);
  EXPECT_LT(fit.statistics.max_abs, 1e-12);
  // Between the samples too: the spline is the cubic.
  EXPECT_NEAR(fit.function.value(0.0123, -0.0456, 0.0), cubic(0.0123, -0.0456), 1e-12);
  const std::vector<double> qr = leastSquaresByQr(samples, options);
  ASSERT_EQ(qr.size(), fit.function.coefficients().size());
  for (std::size_t k = 0; k < qr.size(); ++k)
    EXPECT_NEAR(fit.function.coefficients()[k], qr[k], 1e-10) << k;
  // The default smoothing leaves a cubic almost untouched.
  options.smoothing = FitOptions{}.smoothing;
  EXPECT_LT(fitSteeringFunction(samples, options).statistics.max_abs, 1e-6);
}

TEST(Spline, DefaultKnotsTakeOneIntervalPerTwoSpacings) {
  FitOptions options;
  options.form = Form::Spline;
  const FitResult fit = fitSteeringFunction(gridSamples(cubic, 21, 41), options);
  EXPECT_EQ(fit.function.knots().z_intervals, 10);
  EXPECT_EQ(fit.function.knots().r_intervals, 20);
  EXPECT_DOUBLE_EQ(fit.function.knots().z.min, -0.08);
  EXPECT_DOUBLE_EQ(fit.function.knots().r.max, 0.075);
}

TEST(Spline, SmoothingDecidesTheKnotsNoSampleReaches) {
  // A corner of the box without samples, as beyond a linkage's travel.
  std::vector<FitSample> samples;
  for (const FitSample& s : gridSamples(cubic, 17, 17))
    if (!(s.z > 0.04 && s.r > 0.03)) samples.push_back(s);
  FitOptions options;
  options.form = Form::Spline;
  options.spline_intervals = {12, 12};
  options.smoothing = 0.0;
  try {
    fitSteeringFunction(samples, options);
    ADD_FAILURE() << "a spline with unreached knots was fitted without smoothing";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fewer intervals, or more smoothing"), std::string::npos)
        << e.what();
  }
  options.smoothing = FitOptions{}.smoothing;
  const FitResult fit = fitSteeringFunction(samples, options);
  EXPECT_LT(fit.statistics.rms, 1e-6);
  EXPECT_TRUE(std::isfinite(fit.function.value(0.07, 0.06, 0.0)));
  // The hole is outside the function's validity, and nothing else is.
  EXPECT_FALSE(fit.function.covers(0.07, 0.06, 0.0, 0.0));
  EXPECT_TRUE(fit.function.covers(0.07, -0.06, 0.0, 0.0));
  EXPECT_TRUE(fit.function.covers(-0.07, 0.06, 0.0, 0.0));
  // A cell is valid only whole: the samples a knot interval or more from the hole are covered,
  // those on the edge of the hole are not.
  const double hz = 0.16 / 12, hr = 0.145 / 12;
  std::size_t edge = 0;
  for (const FitSample& s : samples) {
    if (s.z <= 0.04 - hz - 1e-12 || s.r <= 0.03 - hr - 1e-12) {
      EXPECT_TRUE(fit.function.covers(s.z, s.r, 0.0, 0.0)) << s.z << " " << s.r;
    } else {
      edge += fit.function.covers(s.z, s.r, 0.0, 0.0) ? 0 : 1;
    }
  }
  EXPECT_GT(edge, 0u);
  // The mirror image has its hole at −r.
  const SteeringFunction mirrored = mirroredAcrossCentreline(fit.function, Target::Delta);
  EXPECT_FALSE(mirrored.covers(0.07, -0.06, 0.0, 0.0));
  EXPECT_TRUE(mirrored.covers(0.07, 0.06, 0.0, 0.0));
  // The coefficient file keeps the hole.
  CoefficientFile file;
  file.function = fit.function;
  file.target = Target::Delta;
  file.frame = Frame::Chassis;
  file.provenance = {"s.csv", "v.yaml", std::string(64, 'a'), "0.1.0", {}};
  const std::string text = coefficientFileText(file);
  EXPECT_NE(text.find("\"sampled_cells\""), std::string::npos);
  const CoefficientFile back = parseCoefficientFile(text, "mem.json");
  EXPECT_EQ(back.function.knots().sampled_cells, fit.function.knots().sampled_cells);
  EXPECT_EQ(coefficientFileText(back), text);
}

TEST(Spline, ACellWithinOneSpacingOfAMissingPoseIsNotCovered) {
  // Two spacings per interval, and one pose missing inside cell (9, 9): that cell, and the
  // cells whose edges lie one spacing from the pose (8 and 10 on each axis), are not covered.
  std::vector<FitSample> samples = gridSamples(cubic, 25, 25);
  const double hz = 0.16 / 12, hr = 0.145 / 12;
  const double z_missing = -0.08 + 9.5 * hz, r_missing = -0.07 + 9.5 * hr;
  std::erase_if(samples, [&](const FitSample& s) {
    return std::abs(s.z - z_missing) < 1e-12 && std::abs(s.r - r_missing) < 1e-12;
  });
  ASSERT_EQ(samples.size(), 25u * 25u - 1u);
  FitOptions options;
  options.form = Form::Spline;
  options.spline_intervals = {12, 12};
  const FitResult fit = fitSteeringFunction(samples, options);
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) {
      const bool near = i >= 8 && i <= 10 && j >= 8 && j <= 10;
      EXPECT_EQ(fit.function.covers(-0.08 + (i + 0.5) * hz, -0.07 + (j + 0.5) * hr, 0.0, 0.0),
                !near)
          << "cell " << i << ", " << j;
    }
}

TEST(Spline, KnotsOutOfRangeAreRefused) {
  EXPECT_THROW(
      SteeringFunction(SplineKnots{{0.0, 0.0}, {-1, 1}, 2, 2, {}}, std::vector<double>(25)),
      std::invalid_argument);
  EXPECT_THROW(SteeringFunction(SplineKnots{{-1, 1}, {-1, 1}, 0, 2, {}}, std::vector<double>(15)),
               std::invalid_argument);
  EXPECT_THROW(SteeringFunction(SplineKnots{{-1, 1}, {-1, 1}, 2, 2, {}}, std::vector<double>(24)),
               std::invalid_argument);
  EXPECT_THROW(formMonomials(Form::Spline, {}), std::invalid_argument);
}

CoefficientFile splineFile() {
  CoefficientFile file;
  file.function = randomSpline(11, 1e-3);  // m: a wheel centre's y, millimetres from design
  file.target = Target::WheelCentreY;
  file.frame = Frame::Chassis;
  file.side = Side::Left;
  file.provenance = {
      "out/sweep.csv", "data/vehicles/reference.yaml", std::string(64, 'a'), "0.1.0", {}};
  return file;
}

TEST(Spline, CoefficientFileRoundTripsBitForBit) {
  const CoefficientFile file = splineFile();
  const std::string text = coefficientFileText(file);
  const CoefficientFile back = parseCoefficientFile(text, "mem.json");
  EXPECT_EQ(coefficientFileText(back), text);
  EXPECT_EQ(back.function.form(), Form::Spline);
  EXPECT_EQ(back.function.coefficients(), file.function.coefficients());
  EXPECT_EQ(back.function.value(0.01, 0.02, 0.0), file.function.value(0.01, 0.02, 0.0));
}

std::string errorOf(const std::string& text) {
  try {
    parseCoefficientFile(text, "bad.json");
  } catch (const CoefficientFileError& e) {
    return e.what();
  }
  return "";
}

void replaceOnce(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

TEST(Spline, AnAbsurdControlPointIsFoundWhereverItHides) {
  // 32 intervals: basis 3's support, (0, 4h), lies between the points of a 9-point grid.
  const SplineKnots knots{{-0.08, 0.08}, {-0.08, 0.08}, 32, 4, {}};
  std::vector<double> c(knots.coefficientCount(), 0.001);
  c[static_cast<std::size_t>(3 * knots.rBasisCount() + 2)] = 1e3;  // m
  CoefficientFile file = splineFile();
  file.function = SteeringFunction(knots, c);
  file.function.z_range = knots.z;
  file.function.r_range = knots.r;
  const std::string error = errorOf(coefficientFileText(file));
  EXPECT_NE(error.find("within 0.5 m of its design value"), std::string::npos) << error;
}

TEST(Spline, MalformedCoefficientFilesAreRefusedWithTheField) {
  const std::string good = coefficientFileText(splineFile());
  std::string text = good;
  replaceOnce(text, "\"z_intervals\": 5", "\"z_intervals\": 4");
  EXPECT_NE(errorOf(text).find("function.control_points"), std::string::npos) << errorOf(text);
  EXPECT_NE(errorOf(text).find("70 numbers"), std::string::npos) << errorOf(text);
  text = good;
  replaceOnce(text, "\"r_intervals\": 7", "\"r_intervals\": 0");
  EXPECT_NE(errorOf(text).find("function.knots.r_intervals"), std::string::npos) << errorOf(text);
  text = good;
  replaceOnce(text, "\"frame\": \"chassis\"", "\"frame\": \"road\"");
  EXPECT_NE(errorOf(text).find("'chassis' for"), std::string::npos) << errorOf(text);
  text = good;
  replaceOnce(text, "\"r_intervals\": 7", "\"r_intervals\": 7, \"sampled_cells\": [\"#######\"]");
  EXPECT_NE(errorOf(text).find("function.knots.sampled_cells"), std::string::npos) << errorOf(text);
  EXPECT_NE(errorOf(text).find("5 texts (one per z interval) of 7 characters"), std::string::npos)
      << errorOf(text);
  // A span whose width overflows is refused as a file's error, not thrown from inside.
  text = good;
  replaceOnce(text, "\"z_m\": [\n        -0.08,\n        0.08",
              "\"z_m\": [\n        -1.5e308,\n        1.5e308");
  EXPECT_NE(errorOf(text).find("a finite max - min"), std::string::npos) << errorOf(text);
  // No sampled cell at the design position.
  text = good;
  replaceOnce(text, "\"r_intervals\": 7",
              "\"r_intervals\": 7, \"sampled_cells\": [\".......\", \".......\", \".......\", "
              "\".......\", \".......\"]");
  EXPECT_NE(errorOf(text).find("at z = r = 0, the design position"), std::string::npos)
      << errorOf(text);
  text = good;
  replaceOnce(text, "\"z_m\": [\n        -0.08", "\"z_m\": [\n        0.09");
  EXPECT_NE(errorOf(text).find("function.knots.z_m"), std::string::npos) << errorOf(text);
}

}  // namespace
}  // namespace steercal::fit

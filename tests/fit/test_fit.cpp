// The Ceres fit: recovery of known coefficients, agreement with a direct QR solve, robust
// losses and sub-ranges, and the reference car's sweep (residual bounds, mirror identity).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "reference_car.hpp"
#include "steercal/common/units.hpp"
#include "steercal/fit/fit.hpp"

namespace steercal::fit {
namespace {

/// The demo grid: full rack travel, ±80 mm of LCA_U travel, ±6° of roll.
const SweepGrid kDemoGrid{
    {-0.0745, 0.0745, 41}, {-0.08, 0.08, 21}, {-6 * kRadiansPerDegree, 6 * kRadiansPerDegree, 11}};

const SweepResult& referenceSweep() {
  static const SweepResult sweep = runSweep(testing::referenceCar(), kDemoGrid);
  return sweep;
}

/// Coefficients of O(1) effect at the edge of the grid, in SI units.
std::vector<double> knownCoefficients(Form form, const FormDegrees& degrees, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> c;
  for (const Monomial& m : formMonomials(form, degrees))
    c.push_back(
        0.1 * u(rng) /
        (std::pow(0.08, m.z) * std::pow(0.0745, m.r) * std::pow(6 * kRadiansPerDegree, m.phi)));
  return c;
}

std::vector<FitSample> samplesOf(const SteeringFunction& truth, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  std::vector<FitSample> samples;
  for (int ir = 0; ir < kDemoGrid.rack.count; ++ir)
    for (int iz = 0; iz < kDemoGrid.height.count; ++iz)
      for (int iphi = 0; iphi < kDemoGrid.roll.count; ++iphi) {
        const double z = kDemoGrid.height.value(iz), r = kDemoGrid.rack.value(ir),
                     phi = kDemoGrid.roll.value(iphi);
        samples.push_back(
            {z, r, phi, truth.value(z, r, phi) + (noise > 0 ? gauss(rng) : 0.0), 1.0});
      }
  return samples;
}

/// Largest coefficient difference, each measured by its effect at the edge of the grid.
double worstEdgeEffect(const std::vector<Monomial>& terms, const std::vector<double>& a,
                       const std::vector<double>& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const Monomial& m = terms[k];
    const double edge =
        std::pow(0.08, m.z) * std::pow(0.0745, m.r) * std::pow(6 * kRadiansPerDegree, m.phi);
    worst = std::max(worst, std::abs(a[k] - b[k]) * edge);
  }
  return worst;
}

struct Case {
  Form form;
  FormDegrees degrees;
};
const Case kCases[] = {
    {Form::Eq19, {}}, {Form::Eq20, {}}, {Form::Eq20, {3, 3, 2}}, {Form::Poly, {4, 3, 2}}};

TEST(Fit, RecoversKnownCoefficientsWithoutNoise) {
  for (const Case& c : kCases) {
    const SteeringFunction truth(c.form, c.degrees, knownCoefficients(c.form, c.degrees, 11));
    FitOptions options;
    options.form = c.form;
    options.degrees = c.degrees;
    const FitResult fit = fitSteeringFunction(samplesOf(truth, 0.0, 0), options);
    // 1e-10 rad of effect at the grid's edge, for coefficients of 0.1 rad of effect there.
    EXPECT_LT(worstEdgeEffect(truth.monomials(), fit.function.coefficients(), truth.coefficients()),
              1e-10)
        << formName(c.form);
    EXPECT_LT(fit.statistics.rms, 1e-12);
    EXPECT_TRUE(fit.solver.converged);
  }
}

// With Gaussian noise σ the fit's error against the truth is about σ·√(p/N), here 0.05σ;
// the test allows 0.15σ. The residual RMS is σ·√((N−p)/N) to within 5 %.
TEST(Fit, RecoversKnownCoefficientsWithinTheNoise) {
  const double sigma = 1e-4;
  const SteeringFunction truth(Form::Eq20, {}, knownCoefficients(Form::Eq20, {}, 5));
  const auto samples = samplesOf(truth, sigma, 42);
  FitOptions options;
  const FitResult fit = fitSteeringFunction(samples, options);
  double error_sq = 0.0;
  for (const FitSample& s : samples) {
    const double e = fit.function.value(s.z, s.r, s.phi) - truth.value(s.z, s.r, s.phi);
    error_sq += e * e;
  }
  const double n = static_cast<double>(samples.size());
  EXPECT_LT(std::sqrt(error_sq / n), 0.15 * sigma);
  EXPECT_NEAR(fit.statistics.rms, sigma * std::sqrt((n - 21) / n), 0.05 * sigma);
}

TEST(Fit, CeresAgreesWithQrOnTheReferenceSweep) {
  for (const Case& c : kCases) {
    for (Target target : {Target::Delta, Target::Gamma}) {
      FitOptions options;
      options.form = c.form;
      options.degrees = c.degrees;
      options.edge_weight = 3.0;
      auto samples =
          samplesFromSweep(referenceSweep(), Side::Left, target, Frame::Road, c.form == Form::Eq19);
      const FitResult ceres = fitSteeringFunction(samples, options);
      const std::vector<double> qr = leastSquaresByQr(samples, options);
      EXPECT_LT(worstEdgeEffect(ceres.function.monomials(), ceres.function.coefficients(), qr),
                1e-9)
          << formName(c.form) << " " << targetName(target);
    }
  }
}

TEST(Fit, RobustLossResistsOutliers) {
  const SteeringFunction truth(Form::Eq20, {}, knownCoefficients(Form::Eq20, {}, 9));
  auto samples = samplesOf(truth, 0.0, 0);
  for (std::size_t i = 0; i < samples.size(); i += 97) samples[i].value += 0.2;  // 1 % wild points
  FitOptions plain, robust;
  robust.loss = Loss::Cauchy;
  robust.loss_scale = 1e-3;
  const auto error = [&](const FitResult& fit) {
    return worstEdgeEffect(truth.monomials(), fit.function.coefficients(), truth.coefficients());
  };
  const double plain_error = error(fitSteeringFunction(samples, plain));
  const double robust_error = error(fitSteeringFunction(samples, robust));
  EXPECT_GT(plain_error, 1e-3);
  EXPECT_LT(robust_error, plain_error / 100);
}

TEST(Fit, SubRangeAndLiteralCorrectionSetTheValidity) {
  const auto samples =
      samplesFromSweep(referenceSweep(), Side::Left, Target::Delta, Frame::Road, true);
  FitOptions options;
  options.form = Form::Eq19;
  options.literal_correction = true;
  options.z_range = Range{-0.041, 0.041};
  const FitResult fit = fitSteeringFunction(samples, options);
  EXPECT_EQ(fit.function.r_range.min, 0.0);
  EXPECT_EQ(fit.function.r_range.max, 0.0745);
  EXPECT_NEAR(fit.function.z_range.min, -0.04, 1e-15);
  EXPECT_NEAR(fit.function.z_range.max, 0.04, 1e-15);
  EXPECT_FALSE(fit.function.phi_range.has_value());
  EXPECT_TRUE(fit.function.correction().literal);
  EXPECT_EQ(fit.statistics.samples, 21u * 11u);  // r ≥ 0: 21 values; |z| ≤ 40 mm: 11 values
}

TEST(Fit, RefusesBadOptionsAndRangesWithoutTheDesignPosition) {
  const auto samples = samplesFromSweep(referenceSweep(), Side::Left, Target::Delta, Frame::Road);
  FitOptions one_sided;
  one_sided.r_range = Range{0.01, 0.05};
  try {
    fitSteeringFunction(samples, one_sided);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("r range"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not contain 0"), std::string::npos) << e.what();
  }
  FitOptions no_scale;
  no_scale.loss = Loss::Huber;
  no_scale.loss_scale = 0.0;
  EXPECT_THROW(fitSteeringFunction(samples, no_scale), std::invalid_argument);
  FitOptions literal_eq20;
  literal_eq20.literal_correction = true;
  EXPECT_THROW(fitSteeringFunction(samples, literal_eq20), std::invalid_argument);
}

// The edge weight goes to the ends of each line of the samples actually fitted.
TEST(Fit, EdgeWeightFollowsTheSelectedSamples) {
  const auto samples =
      samplesFromSweep(referenceSweep(), Side::Left, Target::Delta, Frame::Road, true);
  FitOptions options;
  options.form = Form::Eq19;
  options.r_range = Range{-0.0301, 0.0301};
  options.edge_weight = 0.25;
  int edges = 0;
  for (const FitSample& s : selectSamples(samples, options)) {
    const bool rack_end =
        std::abs(std::abs(s.r) - 0.0298) < 1e-9;  // ±29.8 mm: the last grid values inside
    const bool height_end = std::abs(std::abs(s.z) - 0.08) < 1e-12;
    EXPECT_EQ(s.weight, rack_end || height_end ? 0.25 : 1.0) << s.z << " " << s.r;
    edges += s.weight != 1.0;
  }
  EXPECT_EQ(edges, 2 * 17 + 2 * 21 - 4);  // 17 rack values in the range, 21 heights
}

TEST(Fit, RefusesDataThatCannotDetermineTheCoefficients) {
  // One roll value cannot determine eq20's roll terms.
  const auto samples =
      samplesFromSweep(referenceSweep(), Side::Left, Target::Delta, Frame::Road, true);
  try {
    fitSteeringFunction(samples, FitOptions{});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("p01"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fitSteeringFunction(std::vector<FitSample>(5), FitOptions{}), std::invalid_argument);
}

// The honest bounds, measured on the demo grid (docs/fit.md): the paper's eq. 20 is linear
// in r and the reference steering is not over the full rack travel.
TEST(ReferenceCarFit, Eq20ResidualsOverTheDemoGrid) {
  FitOptions linear, cubic;
  cubic.degrees.r = 3;
  const auto delta = samplesFromSweep(referenceSweep(), Side::Left, Target::Delta, Frame::Road);
  const FitResult d1 = fitSteeringFunction(delta, linear);
  const FitResult d3 = fitSteeringFunction(delta, cubic);
  fmt::print("eq20 delta RMS: degree 1 in r {:.4f} deg, degree 3 {:.4f} deg\n",
             d1.statistics.rms / kRadiansPerDegree, d3.statistics.rms / kRadiansPerDegree);
  EXPECT_LT(d1.statistics.rms, 1.70 * kRadiansPerDegree);  // measured 1.648°
  EXPECT_LT(d3.statistics.rms, 0.36 * kRadiansPerDegree);  // measured 0.350°
  EXPECT_LT(d3.statistics.rms, d1.statistics.rms);
  // Within the paper's "r suitably small" (±10 mm of rack), degree 1 is good.
  FitOptions small;
  small.r_range = Range{-0.010, 0.010};
  EXPECT_LT(fitSteeringFunction(delta, small).statistics.rms,
            0.012 * kRadiansPerDegree);  // measured 0.0113°
  const auto gamma = samplesFromSweep(referenceSweep(), Side::Left, Target::Gamma, Frame::Road);
  EXPECT_LT(fitSteeringFunction(gamma, linear).statistics.rms,
            0.83 * kRadiansPerDegree);  // measured 0.828°
  EXPECT_LT(fitSteeringFunction(gamma, cubic).statistics.rms,
            fitSteeringFunction(gamma, linear).statistics.rms);
}

// δ_R(z, r, φ) = −δ_L(z, −r, −φ) and γ_R(z, r, φ) = γ_L(z, −r, −φ) for the symmetric car, so
// the right fit's coefficient of z^i r^j φ^k is ∓(−1)^(j+k) times the left one's.
TEST(ReferenceCarFit, LeftAndRightFitsObeyTheMirrorIdentity) {
  for (Target target : {Target::Delta, Target::Gamma}) {
    for (const Case& c : kCases) {
      FitOptions options;
      options.form = c.form;
      options.degrees = c.degrees;
      const bool eq19 = c.form == Form::Eq19;
      const FitResult left = fitSteeringFunction(
          samplesFromSweep(referenceSweep(), Side::Left, target, Frame::Road, eq19), options);
      const FitResult right = fitSteeringFunction(
          samplesFromSweep(referenceSweep(), Side::Right, target, Frame::Road, eq19), options);
      const SteeringFunction mirror = mirroredAcrossCentreline(left.function, target);
      const std::vector<double>& mirrored = mirror.coefficients();
      EXPECT_LT(worstEdgeEffect(left.function.monomials(), right.function.coefficients(), mirrored),
                1e-12)
          << formName(c.form) << " " << targetName(target);
      EXPECT_NEAR(left.statistics.rms, right.statistics.rms, 1e-15);
    }
  }
}

}  // namespace
}  // namespace steercal::fit

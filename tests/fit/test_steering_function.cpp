// Steering functions: the forms' terms and names, gradients, the correction term and
// validity counting.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "steercal/fit/steering_function.hpp"

namespace steercal::fit {
namespace {

std::vector<double> randomCoefficients(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<double> c(n);
  for (double& x : c) x = u(rng);
  return c;
}

TEST(SteeringFunction, FormsHaveThePapersTerms) {
  const auto eq19 = formMonomials(Form::Eq19, {});
  ASSERT_EQ(eq19.size(), 7u);
  EXPECT_EQ(eq19[0].name, "a0");
  EXPECT_EQ(eq19[3].name, "a3");
  EXPECT_EQ(eq19[3].z, 3);
  EXPECT_EQ(eq19[6].name, "b2");
  EXPECT_EQ(eq19[6].r, 1);
  const auto eq20 = formMonomials(Form::Eq20, {});
  ASSERT_EQ(eq20.size(), 21u);  // paper §4: 12 p_jk and 9 q_jk
  EXPECT_EQ(eq20[0].name, "p00");
  EXPECT_EQ(eq20[11].name, "p32");
  EXPECT_EQ(eq20[11].z, 3);
  EXPECT_EQ(eq20[11].phi, 2);
  EXPECT_EQ(eq20[20].name, "q22");
  EXPECT_EQ(eq20[20].r, 1);
  EXPECT_EQ(formMonomials(Form::Eq20, {3, 3, 2}).size(), 21u + 2 * 9);
  EXPECT_EQ(formMonomials(Form::Poly, {3, 1, 2}).size(), 24u);
  EXPECT_THROW(formMonomials(Form::Eq20, {3, 0, 2}), std::invalid_argument);
  EXPECT_THROW(formMonomials(Form::Poly, {9, 1, 1}), std::invalid_argument);
}

TEST(SteeringFunction, GradientMatchesCentralDifferences) {
  for (const auto& [form, degrees] : {std::pair{Form::Eq19, FormDegrees{}},
                                      {Form::Eq20, FormDegrees{}},
                                      {Form::Eq20, FormDegrees{3, 3, 2}},
                                      {Form::Poly, FormDegrees{4, 3, 2}}}) {
    Correction correction;
    if (form == Form::Eq19) correction.c = {0.5, 0.01, -1e-4, 2e-6};
    const SteeringFunction f(
        form, degrees, randomCoefficients(formMonomials(form, degrees).size(), 7), correction);
    const double h = 1e-6;
    for (auto [z, r, phi] :
         {std::tuple{0.03, -0.02, 0.05}, {-0.07, 0.06, -0.1}, {0.0, 0.0005, 0.0}}) {
      const ValueAndGradient g = f.evaluate(z, r, phi, 20.0);
      EXPECT_NEAR(g.value, f.value(z, r, phi, 20.0), 0.0);
      EXPECT_NEAR(g.d_dz, (f.value(z + h, r, phi, 20.0) - f.value(z - h, r, phi, 20.0)) / (2 * h),
                  1e-7);
      EXPECT_NEAR(g.d_dr,
                  (f.value(z, r + h / 10, phi, 20.0) - f.value(z, r - h / 10, phi, 20.0)) / (h / 5),
                  1e-6);
      EXPECT_NEAR(g.d_dphi, (f.value(z, r, phi + h, 20.0) - f.value(z, r, phi - h, 20.0)) / (2 * h),
                  1e-7);
    }
  }
}

TEST(SteeringFunction, HessianMatchesCentralDifferencesOfTheGradient) {
  for (const auto& [form, degrees] : {std::pair{Form::Eq19, FormDegrees{}},
                                      {Form::Eq20, FormDegrees{}},
                                      {Form::Eq20, FormDegrees{3, 3, 2}},
                                      {Form::Poly, FormDegrees{4, 3, 2}}}) {
    for (bool literal : {false, true}) {
      Correction correction;
      if (form == Form::Eq19) correction.c = {0.5, 0.01, -1e-4, 2e-6};
      correction.literal = literal;
      const SteeringFunction f(
          form, degrees, randomCoefficients(formMonomials(form, degrees).size(), 11), correction);
      // Rack steps well inside the correction's r0 = 1 mm scale, and no point at r = 0
      // (the odd correction's second derivative jumps there).
      const double h = 1e-6, hr = 1e-8;
      for (auto [z, r, phi] :
           {std::tuple{0.03, -0.002, 0.05}, {-0.07, 0.0006, -0.1}, {0.01, 0.004, 0.02}}) {
        const ValueGradientHessian H = f.evaluateWithHessian(z, r, phi, 20.0);
        const ValueAndGradient g = f.evaluate(z, r, phi, 20.0);
        EXPECT_EQ(H.value, g.value);
        EXPECT_EQ(H.d_dz, g.d_dz);
        EXPECT_EQ(H.d_dr, g.d_dr);
        EXPECT_EQ(H.d_dphi, g.d_dphi);
        auto dz = [&](double step) {
          return (f.evaluate(z + step, r, phi, 20.0).d_dz -
                  f.evaluate(z - step, r, phi, 20.0).d_dz) /
                 (2 * step);
        };
        const ValueAndGradient r_plus = f.evaluate(z, r + hr, phi, 20.0),
                               r_minus = f.evaluate(z, r - hr, phi, 20.0);
        const ValueAndGradient p_plus = f.evaluate(z, r, phi + h, 20.0),
                               p_minus = f.evaluate(z, r, phi - h, 20.0);
        const double scale = 1.0 + std::abs(H.d_dr_dr) * 1e-6;
        EXPECT_NEAR(H.d_dz_dz, dz(h), 1e-5);
        EXPECT_NEAR(H.d_dz_dr, (r_plus.d_dz - r_minus.d_dz) / (2 * hr), 1e-5);
        EXPECT_NEAR(H.d_dr_dr, (r_plus.d_dr - r_minus.d_dr) / (2 * hr), 1e-4 * scale);
        EXPECT_NEAR(H.d_dr_dphi, (r_plus.d_dphi - r_minus.d_dphi) / (2 * hr), 1e-5);
        EXPECT_NEAR(H.d_dz_dphi, (p_plus.d_dz - p_minus.d_dz) / (2 * h), 1e-5);
        EXPECT_NEAR(H.d_dphi_dphi, (p_plus.d_dphi - p_minus.d_dphi) / (2 * h), 1e-5);
        EXPECT_NEAR(H.alongTwice(1.0, 2.0, -1.0),
                    H.d_dz_dz + 4 * H.d_dr_dr + H.d_dphi_dphi +
                        2 * (2 * H.d_dz_dr - H.d_dz_dphi - 2 * H.d_dr_dphi),
                    1e-9 * scale);
      }
      if (form != Form::Eq19) break;
    }
  }
}

TEST(SteeringFunction, Eq19IsTheFormulaOfThePaper) {
  const std::vector<double> c = {0.01, 0.2, -3.0, 40.0, -7.0, 0.5, -20.0};  // a0..a3, b0..b2
  Correction correction;
  correction.c = {0.3, 0.02, 0.001, -1e-5};
  const SteeringFunction f(Form::Eq19, {}, c, correction);
  const double z = 0.04, r = 0.012, v = 25.0;
  const double a0 = c[0] + c[1] * z + c[2] * z * z + c[3] * z * z * z;
  const double a1 = c[4] + c[5] * z + c[6] * z * z;
  const double cr = 0.3 + 0.02 * v + 0.001 * v * v - 1e-5 * v * v * v;
  EXPECT_NEAR(f.value(z, r, 0.0, v), a0 + a1 * r - cr * r * (1 - std::exp(-r / 1e-3)), 1e-15);
  EXPECT_NEAR(f.value(z, r, 0.3, v), f.value(z, r, 0.0, v), 0.0) << "eq19 ignores roll";
}

// docs/fit.md: the odd form sign(r)|r|(1 − e^{−|r|/r0}) keeps δ's correction antisymmetric;
// the literal form agrees with it for r ≥ 0 and grows without bound for r < 0.
TEST(SteeringFunction, CorrectionTermIsOddAndTheLiteralFormAgreesForPositiveRack) {
  Correction odd;
  odd.c = {1.0, 0, 0, 0};
  Correction literal = odd;
  literal.literal = true;
  const std::vector<double> zero(7, 0.0);
  const SteeringFunction f(Form::Eq19, {}, zero, odd), g(Form::Eq19, {}, zero, literal);
  for (double r : {1e-4, 1e-3, 5e-3, 0.05}) {
    EXPECT_DOUBLE_EQ(f.value(0, -r, 0), -f.value(0, r, 0));
    EXPECT_DOUBLE_EQ(g.value(0, r, 0), f.value(0, r, 0));
  }
  EXPECT_EQ(f.value(0, 0, 0), 0.0);
  EXPECT_GT(std::abs(g.value(0, -0.05, 0)), 1e10) << "the printed form diverges for r < 0";
}

TEST(SteeringFunction, CoversItsValidityRangesOnly) {
  SteeringFunction f(Form::Eq20, {}, randomCoefficients(21, 3));
  f.z_range = {-0.08, 0.08};
  f.r_range = {-0.07, 0.07};
  f.phi_range = Range{-0.1, 0.1};
  EXPECT_TRUE(f.covers(0.0, 0.0, 0.0, 0.0));
  EXPECT_TRUE(f.covers(0.08, -0.07, 0.1, 0.0));
  EXPECT_FALSE(f.covers(0.09, 0.0, 0.0, 0.0));
  EXPECT_FALSE(f.covers(0.0, 0.071, 0.0, 0.0));
  EXPECT_FALSE(f.covers(0.0, 0.0, -0.2, 0.0));
}

// C_r(V) is a cubic fitted over crv's speeds; beyond them it is extrapolated.
TEST(SteeringFunction, SpeedsOutsideTheCorrectionsFittedSpeedsAreNotCovered) {
  Correction correction;
  correction.c = {0.3, 0.02, 0.001, -1e-5};
  correction.speeds = Range{20.0, 40.0};
  SteeringFunction f(Form::Eq19, {}, std::vector<double>(7, 0.01), correction);
  f.z_range = {-0.08, 0.08};
  f.r_range = {-0.07, 0.07};
  EXPECT_TRUE(f.covers(0.0, 0.01, 0.0, 20.0));
  EXPECT_TRUE(f.covers(0.0, 0.01, 0.0, 40.0));
  EXPECT_FALSE(f.covers(0.0, 0.01, 0.0, 45.0));
  EXPECT_FALSE(f.covers(0.0, 0.01, 0.0, 10.0));
  // Without a correction, or without its recorded speeds, the speed plays no part.
  SteeringFunction plain(Form::Eq19, {}, std::vector<double>(7, 0.01));
  plain.z_range = f.z_range;
  plain.r_range = f.r_range;
  EXPECT_TRUE(plain.covers(0.0, 0.01, 0.0, 90.0));
  correction.speeds.reset();
  SteeringFunction older(Form::Eq19, {}, std::vector<double>(7, 0.01), correction);
  older.z_range = f.z_range;
  older.r_range = f.r_range;
  EXPECT_TRUE(older.covers(0.0, 0.01, 0.0, 90.0));
}

TEST(SteeringFunction, MirrorImageIsTheOtherWheelsFunction) {
  Correction correction;
  correction.c = {0.2, 0.01, 0, 0};
  SteeringFunction left(Form::Eq19, {}, randomCoefficients(7, 4), correction);
  left.z_range = {-0.08, 0.08};
  left.r_range = {-0.02, 0.07};
  SteeringFunction eq20(Form::Eq20, {3, 3, 2}, randomCoefficients(39, 5));
  eq20.phi_range = Range{-0.1, 0.05};
  for (const SteeringFunction* f : {&left, &eq20}) {
    const SteeringFunction delta = mirroredAcrossCentreline(*f, Target::Delta);
    for (auto [z, r, phi] : {std::tuple{0.03, -0.02, 0.05}, {-0.07, 0.06, -0.1}}) {
      EXPECT_NEAR(delta.value(z, r, phi, 20.0), -f->value(z, -r, -phi, 20.0), 1e-14);
    }
  }
  EXPECT_EQ(mirroredAcrossCentreline(left, Target::Delta).r_range.min, -0.07);
  EXPECT_EQ(mirroredAcrossCentreline(eq20, Target::Gamma).phi_range->max, 0.1);
  const SteeringFunction gamma = mirroredAcrossCentreline(eq20, Target::Gamma);
  EXPECT_NEAR(gamma.value(0.01, 0.02, 0.03), eq20.value(0.01, -0.02, -0.03), 1e-14);
  EXPECT_THROW(mirroredAcrossCentreline(left, Target::Gamma), std::invalid_argument);
}

TEST(SteeringFunction, RejectsInconsistentDefinitions) {
  EXPECT_THROW(SteeringFunction(Form::Eq20, {}, std::vector<double>(20)), std::invalid_argument);
  // Eq. 19's correction, which tuning may give eq. 20 too, belongs to no other form.
  Correction c;
  c.c[0] = 1.0;
  EXPECT_NO_THROW(SteeringFunction(Form::Eq20, {}, std::vector<double>(21), c));
  EXPECT_THROW(SteeringFunction(Form::Poly, {1, 1, 0}, std::vector<double>(4), c),
               std::invalid_argument);
}

}  // namespace
}  // namespace steercal::fit

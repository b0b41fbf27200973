// The shape-preserving cubic (common/pchip.hpp): through its points, C¹, never overshooting,
// exact for straight lines, its slope against finite differences and its integral against
// quadrature.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "steercal/common/pchip.hpp"

namespace steercal {
namespace {

const PchipInterpolant kStop({0.0, 0.010, 0.020, 0.025}, {0.0, 2500.0, 10000.0, 10500.0});

TEST(Pchip, PassesThroughItsPointsAndIsContinuousInSlopeAcrossThem) {
  for (std::size_t k = 0; k < kStop.x().size(); ++k) {
    double y = 0.0, slope = 0.0;
    kStop.evaluate(kStop.x()[k], y, slope);
    EXPECT_NEAR(y, kStop.y()[k], 1e-9);
    if (k == 0 || k + 1 == kStop.x().size()) continue;
    double below = 0.0, above = 0.0, ignored = 0.0;
    kStop.evaluate(kStop.x()[k] - 1e-12, ignored, below);
    kStop.evaluate(kStop.x()[k] + 1e-12, ignored, above);
    EXPECT_NEAR(below, above, 1e-6 * std::abs(above)) << "at point " << k;
  }
}

TEST(Pchip, RisingDataRiseEverywhereWithoutOvershoot) {
  // A sharp knee, which a natural spline would overshoot.
  const PchipInterpolant knee({0.0, 1.0, 2.0, 3.0}, {0.0, 0.0, 1.0, 1.0});
  double previous = -1.0;
  for (int i = 0; i <= 3000; ++i) {
    double y = 0.0, slope = 0.0;
    knee.evaluate(i * 1e-3, y, slope);
    EXPECT_GE(y, previous - 1e-15) << i;
    EXPECT_GE(y, -1e-15);
    EXPECT_LE(y, 1.0 + 1e-15);
    EXPECT_GE(slope, -1e-12);
    previous = y;
  }
}

TEST(Pchip, ReproducesAStraightLineAndContinuesAlongItsEndSlope) {
  const PchipInterpolant line({-1.0, 0.5, 2.0, 4.0}, {-3.0, 1.5, 6.0, 12.0});  // y = 3x
  for (double x : {-1.0, -0.3, 0.5, 1.7, 3.9, 7.0}) {
    double y = 0.0, slope = 0.0;
    line.evaluate(x, y, slope);
    EXPECT_NEAR(y, 3.0 * x, 1e-12) << x;
    EXPECT_NEAR(slope, 3.0, 1e-12) << x;
    EXPECT_NEAR(line.integral(x), 1.5 * (x * x - 1.0), 1e-12) << x;
  }
}

TEST(Pchip, SlopeMatchesCentralDifferencesAndIntegralMatchesQuadrature) {
  for (double x : {0.001, 0.0049, 0.013, 0.0199, 0.022, 0.03}) {
    double y = 0.0, slope = 0.0, up = 0.0, down = 0.0, ignored = 0.0;
    kStop.evaluate(x, y, slope);
    const double h = 1e-7;
    kStop.evaluate(x + h, up, ignored);
    kStop.evaluate(x - h, down, ignored);
    EXPECT_NEAR(slope, (up - down) / (2 * h), 1e-5 * std::abs(slope)) << x;
    // Simpson's rule on 2000 panels, exact to rounding for the cubics between points.
    double sum = 0.0;
    const int n = 2000;
    for (int i = 0; i <= n; ++i) {
      double f = 0.0;
      kStop.evaluate(x * i / n, f, ignored);
      sum += f * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
    }
    EXPECT_NEAR(kStop.integral(x), sum * x / (3.0 * n), 1e-6 * kStop.integral(x) + 1e-12) << x;
  }
}

TEST(Pchip, RefusesTooFewOrUnorderedPoints) {
  EXPECT_THROW(PchipInterpolant({0.0}, {0.0}), std::invalid_argument);
  EXPECT_THROW(PchipInterpolant({0.0, 0.0}, {0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(PchipInterpolant({0.0, 1.0}, {0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace steercal

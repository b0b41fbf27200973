#include "steercal/common/cubic_spline.hpp"

namespace steercal {

NaturalCubicSpline::NaturalCubicSpline(std::vector<double> knots, std::vector<double> values)
    : knots_(std::move(knots)), values_(std::move(values)) {
  const std::size_t n = knots_.size();
  curvatures_.assign(n, 0.0);
  if (n < 3) return;
  // The tridiagonal system of the interior second derivatives, by the Thomas algorithm (it
  // is diagonally dominant).
  std::vector<double> diagonal(n, 0.0), rhs(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double h0 = knots_[i] - knots_[i - 1], h1 = knots_[i + 1] - knots_[i];
    diagonal[i] = (h0 + h1) / 3.0;
    rhs[i] = (values_[i + 1] - values_[i]) / h1 - (values_[i] - values_[i - 1]) / h0;
    if (i > 1) {
      const double sub = h0 / 6.0, factor = sub / diagonal[i - 1];
      diagonal[i] -= factor * sub;
      rhs[i] -= factor * rhs[i - 1];
    }
  }
  for (std::size_t i = n - 2; i >= 1; --i) {
    const double super = (knots_[i + 1] - knots_[i]) / 6.0;
    curvatures_[i] = (rhs[i] - super * curvatures_[i + 1]) / diagonal[i];
  }
}

double NaturalCubicSpline::endSlope(std::size_t end) const {
  const std::size_t last = knots_.size() - 1;
  const std::size_t i = end == 0 ? 0 : last - 1;
  const double width = knots_[i + 1] - knots_[i];
  const double chord = (values_[i + 1] - values_[i]) / width;
  return end == 0 ? chord - width * (2.0 * curvatures_[0] + curvatures_[1]) / 6.0
                  : chord + width * (curvatures_[last - 1] + 2.0 * curvatures_[last]) / 6.0;
}

}  // namespace steercal

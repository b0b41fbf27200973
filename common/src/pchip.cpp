#include "steercal/common/pchip.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace steercal {
namespace {

/// The Hermite basis at s ∈ [0, 1] (h00, h10, h01, h11), and its integral from 0 to s.
struct Hermite {
  double h00, h10, h01, h11;
  static Hermite at(double s) {
    const double s2 = s * s, s3 = s2 * s;
    return {2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2};
  }
  static Hermite integral(double s) {
    const double s2 = s * s, s3 = s2 * s, s4 = s3 * s;
    return {s4 / 2 - s3 + s, s4 / 4 - 2 * s3 / 3 + s2 / 2, -s4 / 2 + s3, s4 / 4 - s3 / 3};
  }
};

/// Fritsch–Butland's end slope: the three-point estimate, kept the sign of the first secant
/// and at most three times it when the data turn.
double endSlope(double h0, double h1, double d0, double d1) {
  const double slope = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
  if (slope * d0 <= 0.0) return 0.0;
  if (d0 * d1 < 0.0 && std::abs(slope) > std::abs(3 * d0)) return 3 * d0;
  return slope;
}

}  // namespace

PchipInterpolant::PchipInterpolant(std::vector<double> x, std::vector<double> y)
    : x_(std::move(x)), y_(std::move(y)) {
  const std::size_t n = x_.size();
  if (n < 2 || y_.size() != n)
    throw std::invalid_argument("pchip: needs two or more (x, y) points");
  std::vector<double> h(n - 1), secant(n - 1);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = x_[k + 1] - x_[k];
    if (!(h[k] > 0.0)) throw std::invalid_argument("pchip: x must increase strictly");
    secant[k] = (y_[k + 1] - y_[k]) / h[k];
  }
  slopes_.assign(n, secant.front());
  if (n > 2) {
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const double a = secant[k - 1], b = secant[k];
      if (a * b <= 0.0) {
        slopes_[k] = 0.0;  // a local extremum stays flat
        continue;
      }
      const double w1 = 2 * h[k] + h[k - 1], w2 = h[k] + 2 * h[k - 1];
      slopes_[k] = (w1 + w2) / (w1 / a + w2 / b);
    }
    slopes_.front() = endSlope(h[0], h[1], secant[0], secant[1]);
    slopes_.back() = endSlope(h[n - 2], h[n - 3], secant[n - 2], secant[n - 3]);
  }
  cumulative_.assign(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const Hermite w = Hermite::integral(1.0);
    cumulative_[k + 1] =
        cumulative_[k] + h[k] * (w.h00 * y_[k] + w.h10 * h[k] * slopes_[k] + w.h01 * y_[k + 1] +
                                 w.h11 * h[k] * slopes_[k + 1]);
  }
}

std::size_t PchipInterpolant::pieceOf(double at) const {
  const auto above = std::upper_bound(x_.begin(), x_.end(), at);
  const auto k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(above - x_.begin(), 1)) - 1;
  return std::min(k, x_.size() - 2);
}

void PchipInterpolant::evaluate(double at, double& y, double& slope) const {
  if (at >= x_.back()) {
    slope = slopes_.back();
    y = y_.back() + slope * (at - x_.back());
    return;
  }
  const std::size_t k = pieceOf(at);
  const double h = x_[k + 1] - x_[k], s = (at - x_[k]) / h;
  const Hermite b = Hermite::at(s);
  y = b.h00 * y_[k] + b.h10 * h * slopes_[k] + b.h01 * y_[k + 1] + b.h11 * h * slopes_[k + 1];
  const double s2 = s * s;
  slope = (6 * s2 - 6 * s) / h * y_[k] + (3 * s2 - 4 * s + 1) * slopes_[k] +
          (-6 * s2 + 6 * s) / h * y_[k + 1] + (3 * s2 - 2 * s) * slopes_[k + 1];
}

double PchipInterpolant::integral(double at) const {
  if (at >= x_.back()) {
    const double d = at - x_.back();
    return cumulative_.back() + y_.back() * d + 0.5 * slopes_.back() * d * d;
  }
  const std::size_t k = pieceOf(at);
  const double h = x_[k + 1] - x_[k];
  const Hermite w = Hermite::integral((at - x_[k]) / h);
  return cumulative_[k] + h * (w.h00 * y_[k] + w.h10 * h * slopes_[k] + w.h01 * y_[k + 1] +
                               w.h11 * h * slopes_[k + 1]);
}

}  // namespace steercal

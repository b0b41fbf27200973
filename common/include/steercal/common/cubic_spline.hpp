#pragma once
// A natural cubic spline y(x) through tabulated points, evaluated with its first two
// derivatives for any scalar type (double, ceres::Jet). Beyond the end points it continues
// along its end tangents; natural splines have zero curvature there, so the extension is C².

#include <algorithm>
#include <vector>

#include "steercal/common/rotation.hpp"

namespace steercal {

class NaturalCubicSpline {
 public:
  NaturalCubicSpline() = default;
  /// Knots must be strictly increasing (the caller checks, and names the offending entry).
  NaturalCubicSpline(std::vector<double> knots, std::vector<double> values);

  const std::vector<double>& knots() const { return knots_; }

  template <typename T>
  void evaluate(const T& x, T& y, T& dy, T& ddy) const {
    const std::size_t last = knots_.size() - 1;
    const double at = scalarValue(x);
    if (at <= knots_.front() || at >= knots_.back()) {
      const std::size_t end = at <= knots_.front() ? 0 : last;
      const double slope = endSlope(end);
      y = T(values_[end]) + T(slope) * (x - T(knots_[end]));
      dy = T(slope);
      ddy = T(0.0);
      return;
    }
    const auto above = std::upper_bound(knots_.begin(), knots_.end(), at);
    const auto i = static_cast<std::size_t>(above - knots_.begin()) - 1;
    const double width = knots_[i + 1] - knots_[i];
    const std::vector<double>& m = curvatures_;
    const T a = (T(knots_[i + 1]) - x) / width, b = (x - T(knots_[i])) / width;
    y = a * values_[i] + b * values_[i + 1] +
        ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * (width * width / 6.0);
    dy = T((values_[i + 1] - values_[i]) / width) -
         (T(3.0) * a * a - T(1.0)) * (width * m[i] / 6.0) +
         (T(3.0) * b * b - T(1.0)) * (width * m[i + 1] / 6.0);
    ddy = a * m[i] + b * m[i + 1];
  }

 private:
  double endSlope(std::size_t end) const;
  std::vector<double> knots_, values_, curvatures_;
};

}  // namespace steercal

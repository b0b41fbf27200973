#pragma once
// A smooth curve fixed in a body, for the point-on-path constraint (paper §2): the natural
// cubic spline through tabulated points, as a guide path or slot is given in Adams.
//
// Frame: the abscissa s runs along the chord from the first point to the last (unit vector
// `axis`, origin at the first point); the curve's offsets across the chord, along `normal1`
// and `normal2` (axis, normal1, normal2 right-handed), are natural cubic splines in s.
// So the curve must be a graph over its chord: abscissae strictly increasing. Beyond the end
// points it continues along its end tangents (natural splines have zero curvature there, so
// the extension is C²).

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "steercal/common/rotation.hpp"

namespace steercal::dynamics {

class SplinePath {
 public:
  /// Throws std::invalid_argument, naming the point, if there are fewer than two points or
  /// the abscissae along the chord are not strictly increasing.
  explicit SplinePath(const std::vector<Eigen::Vector3d>& points);

  const Eigen::Vector3d& origin() const { return origin_; }
  const Eigen::Vector3d& axis() const { return axis_; }
  const Eigen::Vector3d& normal(int k) const { return k == 0 ? normal1_ : normal2_; }

  /// Offset h_k(s) along normal k (k = 0, 1), with its first and second derivatives in s.
  template <typename T>
  void offset(int k, const T& s, T& h, T& dh, T& ddh) const {
    const std::vector<double>& y = offsets_[k];
    const std::vector<double>& m = curvatures_[k];
    const std::size_t last = knots_.size() - 1;
    const double value = scalarValue(s);
    if (value <= knots_.front() || value >= knots_.back()) {
      // Straight on along the end tangent.
      const std::size_t end = value <= knots_.front() ? 0 : last;
      const std::size_t segment = end == 0 ? 0 : last - 1;
      const double width = knots_[segment + 1] - knots_[segment];
      const double slope = (y[segment + 1] - y[segment]) / width +
                           (end == 0 ? -width * (2.0 * m[0] + m[1]) / 6.0 : width * (m[last - 1] + 2.0 * m[last]) / 6.0);
      h = T(y[end]) + T(slope) * (s - T(knots_[end]));
      dh = T(slope);
      ddh = T(0.0);
      return;
    }
    const auto above = std::upper_bound(knots_.begin(), knots_.end(), value);
    const auto i = static_cast<std::size_t>(above - knots_.begin()) - 1;
    const double width = knots_[i + 1] - knots_[i];
    const T a = (T(knots_[i + 1]) - s) / width, b = (s - T(knots_[i])) / width;
    h = a * y[i] + b * y[i + 1] + ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * (width * width / 6.0);
    dh = T((y[i + 1] - y[i]) / width) - (T(3.0) * a * a - T(1.0)) * (width * m[i] / 6.0) +
         (T(3.0) * b * b - T(1.0)) * (width * m[i + 1] / 6.0);
    ddh = a * m[i] + b * m[i + 1];
  }

 private:
  Eigen::Vector3d origin_, axis_, normal1_, normal2_;
  std::vector<double> knots_;           // abscissae s_i
  std::vector<double> offsets_[2];      // h_k(s_i)
  std::vector<double> curvatures_[2];   // h_k''(s_i), zero at both ends
};

}  // namespace steercal::dynamics

#pragma once
// A smooth curve fixed in a body, for the point-on-path constraint (paper §2): the natural
// cubic spline through tabulated points, as a guide path or slot is given in Adams.
//
// Frame: the abscissa s runs along the chord from the first point to the last (unit vector
// `axis`, origin at the first point); the curve's offsets across the chord, along `normal1`
// and `normal2` (axis, normal1, normal2 right-handed), are natural cubic splines in s
// (common/cubic_spline.hpp). So the curve must be a graph over its chord: abscissae
// strictly increasing. Beyond the end points it continues along its end tangents.

#include <Eigen/Core>
#include <vector>

#include "steercal/common/cubic_spline.hpp"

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
    offsets_[k].evaluate(s, h, dh, ddh);
  }

 private:
  Eigen::Vector3d origin_, axis_, normal1_, normal2_;
  NaturalCubicSpline offsets_[2];  // h_k(s)
};

}  // namespace steercal::dynamics

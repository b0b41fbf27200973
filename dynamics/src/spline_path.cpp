#include "steercal/dynamics/mbs/spline_path.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <string>

namespace steercal::dynamics {

SplinePath::SplinePath(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 2)
    throw std::invalid_argument("a path needs at least two points, got " +
                                std::to_string(points.size()));
  origin_ = points.front();
  const Eigen::Vector3d chord = points.back() - points.front();
  if (!(chord.norm() > 0.0))
    throw std::invalid_argument("a path's first and last points must differ");
  axis_ = chord.normalized();
  normal1_ = axis_.unitOrthogonal();
  normal2_ = axis_.cross(normal1_);
  const std::size_t n = points.size();
  std::vector<double> knots(n), offsets[2] = {std::vector<double>(n), std::vector<double>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d e = points[i] - origin_;
    knots[i] = axis_.dot(e);
    offsets[0][i] = normal1_.dot(e);
    offsets[1][i] = normal2_.dot(e);
    if (i > 0 && !(knots[i] > knots[i - 1]))
      throw std::invalid_argument(
          "path point " + std::to_string(i) + " is not beyond point " + std::to_string(i - 1) +
          " along the chord (abscissa " + fmt::format("{:g}", knots[i]) + " m after " +
          fmt::format("{:g}", knots[i - 1]) + " m): the path must be a graph over its chord");
  }
  for (int k = 0; k < 2; ++k) offsets_[k] = NaturalCubicSpline(knots, offsets[k]);
}

}  // namespace steercal::dynamics

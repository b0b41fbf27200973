#include "steercal/dynamics/mbs/spline_path.hpp"

#include <stdexcept>
#include <string>

namespace steercal::dynamics {

SplinePath::SplinePath(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 2)
    throw std::invalid_argument("a path needs at least two points, got " + std::to_string(points.size()));
  origin_ = points.front();
  const Eigen::Vector3d chord = points.back() - points.front();
  if (!(chord.norm() > 0.0)) throw std::invalid_argument("a path's first and last points must differ");
  axis_ = chord.normalized();
  normal1_ = axis_.unitOrthogonal();
  normal2_ = axis_.cross(normal1_);
  const std::size_t n = points.size();
  knots_.resize(n);
  for (int k = 0; k < 2; ++k) offsets_[k].resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d e = points[i] - origin_;
    knots_[i] = axis_.dot(e);
    offsets_[0][i] = normal1_.dot(e);
    offsets_[1][i] = normal2_.dot(e);
    if (i > 0 && !(knots_[i] > knots_[i - 1]))
      throw std::invalid_argument("path point " + std::to_string(i) + " is not beyond point " + std::to_string(i - 1) +
                                  " along the chord (abscissa " + std::to_string(knots_[i]) + " m after " +
                                  std::to_string(knots_[i - 1]) + " m): the path must be a graph over its chord");
  }
  // Natural cubic spline: the tridiagonal system for the interior second derivatives,
  // solved by the Thomas algorithm (it is diagonally dominant).
  for (int k = 0; k < 2; ++k) {
    std::vector<double>& m = curvatures_[k];
    m.assign(n, 0.0);
    if (n < 3) continue;
    const std::vector<double>& y = offsets_[k];
    std::vector<double> diagonal(n, 0.0), rhs(n, 0.0);
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const double h0 = knots_[i] - knots_[i - 1], h1 = knots_[i + 1] - knots_[i];
      diagonal[i] = (h0 + h1) / 3.0;
      rhs[i] = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
      if (i > 1) {
        const double sub = h0 / 6.0, factor = sub / diagonal[i - 1];
        diagonal[i] -= factor * sub;
        rhs[i] -= factor * rhs[i - 1];
      }
    }
    for (std::size_t i = n - 2; i >= 1; --i) {
      const double super = (knots_[i + 1] - knots_[i]) / 6.0;
      m[i] = (rhs[i] - super * m[i + 1]) / diagonal[i];
    }
  }
}

}  // namespace steercal::dynamics

#pragma once
// A table joined by straight lines, held at its end values outside it: the engine's torque
// curve, and a maneuver's recorded samples.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace steercal {

struct LinearSample {
  double value = 0.0;
  double slope = 0.0;  // of the line x is on; 0 outside the table
};

/// y at x on the line from (x0, y0) to (x1, y1), x0 < x1: at x0, y0 exactly (a replay
/// applies what was recorded); elsewhere y0 plus the slope times the distance from x0.
inline LinearSample linearFrom(double x0, double y0, double x1, double y1, double x) {
  const double slope = (y1 - y0) / (x1 - x0);
  return {x == x0 ? y0 : y0 + slope * (x - x0), slope};
}

/// y at x on the lines through (xs, ys), xs increasing with two or more points. At a point,
/// its y exactly, with the slope of the line that starts there; between, the line from the
/// point before.
inline LinearSample linearAt(const std::vector<double>& xs, const std::vector<double>& ys,
                             double x) {
  if (x <= xs.front()) return {ys.front(), 0.0};
  if (x >= xs.back()) return {ys.back(), 0.0};
  const auto k = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
  return linearFrom(xs[k - 1], ys[k - 1], xs[k], ys[k], x);
}

}  // namespace steercal

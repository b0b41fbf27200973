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

/// y at x on the lines through (xs, ys), xs increasing with two or more points. At a point,
/// its y exactly (a replay applies what was recorded); between, the line from the point
/// before, whose slope it is.
inline LinearSample linearAt(const std::vector<double>& xs, const std::vector<double>& ys,
                             double x) {
  if (x <= xs.front()) return {ys.front(), 0.0};
  if (x >= xs.back()) return {ys.back(), 0.0};
  const auto k = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), x) - xs.begin());
  const double slope = (ys[k] - ys[k - 1]) / (xs[k] - xs[k - 1]);
  return {x == xs[k - 1] ? ys[k - 1] : ys[k - 1] + slope * (x - xs[k - 1]), slope};
}

}  // namespace steercal

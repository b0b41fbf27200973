#pragma once
// A shape-preserving piecewise cubic y(x) through tabulated points: Hermite cubics with
// Fritsch–Carlson slopes (Fritsch & Carlson 1980, in the weighted-harmonic-mean form of
// Fritsch & Butland 1984, as MATLAB's pchip). Between two points it never overshoots them, so
// a table that rises rises everywhere; it is C¹. Beyond the last point it continues along its
// end tangent; before the first it is the caller's business (a stop has no force there).
// Used for tables a driver reaches the ends of: the stops' force over compression.

#include <cstddef>
#include <vector>

namespace steercal {

class PchipInterpolant {
 public:
  PchipInterpolant() = default;
  /// At least two points, x strictly increasing (the caller checks, and names the entry).
  PchipInterpolant(std::vector<double> x, std::vector<double> y);

  /// y and dy/dx at `at` (from the first piece's cubic before x₀).
  void evaluate(double at, double& y, double& slope) const;
  /// ∫ y dx from the first point to `at` ≥ x₀, exact for the cubics.
  double integral(double at) const;

  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }

 private:
  std::size_t pieceOf(double at) const;
  std::vector<double> x_, y_, slopes_, cumulative_;
};

}  // namespace steercal

#include "steercal/dynamics/vehicle/step_stability.hpp"

#include <cmath>
#include <limits>

namespace steercal::dynamics {

bool stableAtStep(std::span<const std::complex<double>> eigenvalues, ExplicitMethod method,
                  double h) {
  for (const std::complex<double>& lambda : eigenvalues) {
    if (!(lambda.real() < 0.0)) continue;
    const std::complex<double> z = h * lambda;
    const std::complex<double> r =
        method == ExplicitMethod::Euler
            ? 1.0 + z
            : 1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0;
    if (std::abs(r) > 1.0 + 1e-12) return false;
  }
  return true;
}

double largestStableStep(std::span<const std::complex<double>> eigenvalues, ExplicitMethod method) {
  // Both regions contain a neighbourhood of the origin's left side, and along each ray of a
  // decaying mode their boundary is crossed once: grow h to the first unstable step, then
  // bisect.
  double stable = 0.0, unstable = 1e-6;
  while (stableAtStep(eigenvalues, method, unstable)) {
    stable = unstable;
    unstable *= 2.0;
    if (unstable > 1e9) return std::numeric_limits<double>::infinity();
  }
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (stable + unstable);
    (stableAtStep(eigenvalues, method, mid) ? stable : unstable) = mid;
  }
  return stable;
}

}  // namespace steercal::dynamics

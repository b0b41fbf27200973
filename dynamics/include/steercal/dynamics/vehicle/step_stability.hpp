#pragma once
// The largest stable step of an explicit method for a set of eigenvalues λ of a model's
// linearised equations (docs/reliability.md, "Simulation settings"): a mode that decays in
// the model must decay in the integration, |R(hλ)| <= 1 for every λ with Re λ < 0, where
// R(z) = 1 + z (Euler) or 1 + z + z²/2 + z³/6 + z⁴/24 (RK4) is the method's amplification.
// Growing modes (Re λ >= 0: a free heading, an unstable mode of the model itself) grow under
// any step and are left out. Beyond that step a run gives plausible-looking nonsense.

#include <complex>
#include <span>

namespace steercal::dynamics {

enum class ExplicitMethod { Euler, RungeKutta4 };

/// Whether every decaying mode decays at step h.
bool stableAtStep(std::span<const std::complex<double>> eigenvalues, ExplicitMethod method,
                  double h);

/// The largest such step (bisected to 1e-12 relative), or infinity when no mode decays.
double largestStableStep(std::span<const std::complex<double>> eigenvalues, ExplicitMethod method);

}  // namespace steercal::dynamics

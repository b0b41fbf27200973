#pragma once
// Least-squares fits of steering functions to sweep samples, with Ceres (docs/fit.md).
//
// The forms are linear in their coefficients (the bspline's smoothing rows too), but they
// are fitted as Ceres fits any nonlinear model — one residual block per sample with its
// exact Jacobian — so that robust losses and, later, nonlinear terms work the same way.
// Polynomial variables are scaled by their largest magnitude in the data before fitting,
// for conditioning; the returned coefficients are for the unscaled SI variables.

#include <optional>
#include <vector>

#include "steercal/fit/steering_function.hpp"
#include "steercal/kinematics/sweep.hpp"

namespace steercal::fit {

struct FitSample {
  double z = 0.0, r = 0.0, phi = 0.0;
  double value = 0.0;  // rad, or m for the wheel centre
  double weight = 1.0;
};

enum class Loss { None, Huber, Cauchy, SoftL1 };
inline constexpr EnumNames<Loss, 4> kLossNames{{{"none", Loss::None},
                                                {"huber", Loss::Huber},
                                                {"cauchy", Loss::Cauchy},
                                                {"soft_l1", Loss::SoftL1}}};
const char* lossName(Loss loss);

struct FitOptions {
  Form form = Form::Eq20;
  FormDegrees degrees;
  Loss loss = Loss::None;
  double loss_scale = 1e-3;  // rad: residuals beyond this are down-weighted by the loss
  /// Fit only the samples inside these ranges.
  std::optional<Range> z_range, r_range, phi_range;
  /// The paper's literal correction form g(r) = r(1 − e^{−r/r0}); fits r ≥ 0 only.
  bool literal_correction = false;
  double r0 = 1e-3;  // m, scale of the correction term
  /// Weight of the selected samples at the ends of their rack or height line (the first
  /// and last r at each (z, φ), the first and last z at each (r, φ)); the others weigh 1.
  double edge_weight = 1.0;
  /// bspline: intervals of the uniform knots over the samples' z and r spans; 0 takes one
  /// interval per two spacings of the samples' distinct values (10 for 21 heights).
  struct SplineIntervals {
    int z = 0, r = 0;
  } spline_intervals;
  /// bspline: weight λ of the second-difference penalty as a share of the sample count (each
  /// of P rows weighs √(λ·N/P) for N samples); it decides coefficients no sample reaches.
  double smoothing = 1e-8;
};

struct FitStatistics {
  std::size_t samples = 0;
  double rms = 0.0;                                // the target's unit: rad or m
  double max_abs = 0.0;                            // the same
  double max_z = 0.0, max_r = 0.0, max_phi = 0.0;  // where max_abs occurs
  double r_squared = 0.0;
};

struct FitReport {
  int iterations = 0;  // Ceres iterations
  double solve_seconds = 0.0;
  bool converged = false;
  std::string message;  // Ceres' termination message
};

/// The magnitudes each variable was divided by for conditioning (1 where all zero).
struct VariableScaling {
  double z = 1.0, r = 1.0, phi = 1.0;
};

struct FitResult {
  SteeringFunction function;
  FitStatistics statistics;
  FitReport solver;
  VariableScaling scaling;
};

/// δ or γ of a sweep row in the chosen frame, or a coordinate of its wheel centre (chassis
/// frame only: std::invalid_argument for the road frame).
double sampleValue(const SweepPoint& point, Target target, Frame frame);

/// The ok rows of one side of a sweep as samples of δ or γ in the chosen frame, weight 1.
/// With `zero_roll_only`, only the φ = 0 rows (eq. 19 ignores roll).
std::vector<FitSample> samplesFromSweep(const SweepResult& sweep, Side side, Target target,
                                        Frame frame, bool zero_roll_only = false);

/// Samples kept by the options' sub-range (and r ≥ 0 for the literal correction), with the
/// edge weight applied.
std::vector<FitSample> selectSamples(const std::vector<FitSample>& samples,
                                     const FitOptions& options);

/// The Ceres fit. Validity ranges are the extent of the fitted samples, which must contain
/// the design position (0). Throws std::invalid_argument for bad options, for fewer
/// samples than coefficients, for data that cannot determine them, and std::runtime_error
/// when Ceres does not converge.
FitResult fitSteeringFunction(const std::vector<FitSample>& samples, const FitOptions& options);

/// Unweighted residual statistics of `function` over `samples`.
FitStatistics statisticsOf(const SteeringFunction& function, const std::vector<FitSample>& samples);

/// The reference solution: weighted linear least squares by column-pivoting Householder QR
/// (Eigen), on the same scaled design matrix. Returns SI coefficients.
std::vector<double> leastSquaresByQr(const std::vector<FitSample>& samples,
                                     const FitOptions& options);

}  // namespace steercal::fit

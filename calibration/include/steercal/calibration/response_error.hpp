#pragma once
// How far a model's response is from the reference's on one maneuver (docs/calibration.md, paper
// §5): the RMS error of each tuned channel as a fraction of the reference's peak, their
// weighted mean, and an oscillation measure, the roll-rate energy above a cut-off
// frequency that the model has and the reference has not. The paper warns that
// over-tuning Model 4 makes the body vibrate; this is what catches it.

#include <array>
#include <string>
#include <vector>

#include "steercal/dynamics/vehicle/simulation.hpp"

namespace steercal::calibration {

/// The channels the calibration matches, in this order everywhere.
inline constexpr std::array<const char*, 4> kTunedChannels = {"ay_mps2", "yaw_rate_radps",
                                                              "roll_rate_radps", "roll_rad"};

struct ChannelWeights {
  std::array<double, 4> weight{1.0, 1.0, 1.0, 1.0};  // kTunedChannels order
};

struct ResponseError {
  std::array<double, 4> rms_over_peak{};  // kTunedChannels order
  double weighted = 0.0;                  // Σ w·e / Σ w
  /// max(0, E_hf(model) − E_hf(reference)) / E(reference), on the roll rate: 0 when the
  /// model adds no high-frequency roll motion.
  double oscillation = 0.0;
};

/// ∫ x_hp² dt over uniformly sampled x(t), with x_hp a second-order Butterworth high-pass
/// at `cutoff_hz` (bilinear transform), run forward and backward so that it adds no phase.
/// Throws std::invalid_argument for non-uniform samples or a cut-off at or above Nyquist.
double highFrequencyEnergy(const std::vector<double>& t, const std::vector<double>& x,
                           double cutoff_hz);

/// ∫ x² dt, trapezoidal.
double signalEnergy(const std::vector<double>& t, const std::vector<double>& x);

/// RMS of (model − reference) over the reference's peak for one channel, the model's samples
/// interpolated onto the reference's times. With `residuals`, also the differences scaled so
/// that their sum of squares is the squared result (a least-squares fit's residuals).
/// Throws std::invalid_argument when the reference's channel is zero throughout.
double rmsOverPeak(const dynamics::SimulationResult& model,
                   const dynamics::SimulationResult& reference, const char* channel,
                   double* residuals = nullptr);

/// The model's errors against the reference; the model's samples are interpolated onto the
/// reference's times.
ResponseError responseError(const dynamics::SimulationResult& model,
                            const dynamics::SimulationResult& reference,
                            const ChannelWeights& weights, double oscillation_cutoff_hz);

}  // namespace steercal::calibration

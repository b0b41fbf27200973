#include "steercal/calibration/response_error.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "steercal/calibration/comparison.hpp"

namespace steercal::calibration {
namespace {

/// One pass of the biquad high-pass (direct form I), in place.
void highPassPass(std::vector<double>& x, double b0, double b1, double b2, double a1, double a2) {
  double x1 = x.front(), x2 = x.front(), y1 = 0.0, y2 = 0.0;  // starts at rest on the first sample
  for (double& v : x) {
    const double y = b0 * v + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
    x2 = x1;
    x1 = v;
    y2 = y1;
    y1 = y;
    v = y;
  }
}

}  // namespace

double signalEnergy(const std::vector<double>& t, const std::vector<double>& x) {
  double energy = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i)
    energy += 0.5 * (x[i] * x[i] + x[i - 1] * x[i - 1]) * (t[i] - t[i - 1]);
  return energy;
}

double highFrequencyEnergy(const std::vector<double>& t, const std::vector<double>& x,
                           double cutoff_hz) {
  if (t.size() != x.size() || t.size() < 3)
    throw std::invalid_argument("high-pass energy: needs three or more samples");
  const double dt = t[1] - t[0];
  for (std::size_t i = 1; i < t.size(); ++i)
    if (std::abs((t[i] - t[i - 1]) - dt) > 1e-6 * dt)
      throw std::invalid_argument(
          "high-pass energy: the samples must be uniform in time (a fixed-step run, output every "
          "step)");
  if (!(cutoff_hz > 0.0 && cutoff_hz < 0.5 / dt))
    throw std::invalid_argument(
        "high-pass energy: the cut-off must be between 0 and the Nyquist frequency " +
        fmt::format("{:g}", 0.5 / dt) + " Hz");
  // Bilinear transform of s²/(s² + √2 ω s + ω²) with a pre-warped ω.
  const double k = std::tan(std::numbers::pi * cutoff_hz * dt),
               norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
  const double b0 = norm, b1 = -2.0 * norm, b2 = norm;
  const double a1 = 2.0 * (k * k - 1.0) * norm, a2 = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
  std::vector<double> y = x;
  highPassPass(y, b0, b1, b2, a1, a2);
  std::vector<double> reversed(y.rbegin(), y.rend());
  highPassPass(reversed, b0, b1, b2, a1, a2);
  return signalEnergy(t, reversed);  // the energy does not depend on the direction of time
}

double rmsOverPeak(const dynamics::SimulationResult& model,
                   const dynamics::SimulationResult& reference, const char* channel,
                   double* residuals) {
  const std::vector<double> t_ref = reference.column("t_s"), t = model.column("t_s");
  const std::vector<double> v_ref = reference.column(channel), v = model.column(channel);
  double peak = 0.0;
  for (double x : v_ref) peak = std::max(peak, std::abs(x));
  if (!(peak > 0.0))
    throw std::invalid_argument(std::string("the reference run's ") + channel +
                                " is zero throughout: nothing to match");
  const double scale = 1.0 / (peak * std::sqrt(static_cast<double>(t_ref.size())));
  double sum = 0.0;
  for (std::size_t i = 0; i < t_ref.size(); ++i) {
    const double d = (sampleAt(t, v, t_ref[i]) - v_ref[i]) * scale;
    if (residuals) residuals[i] = d;
    sum += d * d;
  }
  return std::sqrt(sum);
}

ResponseError responseError(const dynamics::SimulationResult& model,
                            const dynamics::SimulationResult& reference,
                            const ChannelWeights& weights, double oscillation_cutoff_hz) {
  ResponseError e;
  const std::vector<double> t_ref = reference.column("t_s"), t = model.column("t_s");
  double weight_sum = 0.0;
  for (std::size_t c = 0; c < kTunedChannels.size(); ++c) {
    e.rms_over_peak[c] = rmsOverPeak(model, reference, kTunedChannels[c]);
    e.weighted += weights.weight[c] * e.rms_over_peak[c];
    weight_sum += weights.weight[c];
  }
  if (!(weight_sum > 0.0)) throw std::invalid_argument("the channel weights must not all be zero");
  e.weighted /= weight_sum;
  const std::vector<double> roll_ref = reference.column("roll_rate_radps");
  std::vector<double> roll(t_ref.size());
  const std::vector<double> roll_model = model.column("roll_rate_radps");
  for (std::size_t i = 0; i < t_ref.size(); ++i) roll[i] = sampleAt(t, roll_model, t_ref[i]);
  const double excess = highFrequencyEnergy(t_ref, roll, oscillation_cutoff_hz) -
                        highFrequencyEnergy(t_ref, roll_ref, oscillation_cutoff_hz);
  e.oscillation = std::max(0.0, excess) / signalEnergy(t_ref, roll_ref);
  return e;
}

}  // namespace steercal::calibration

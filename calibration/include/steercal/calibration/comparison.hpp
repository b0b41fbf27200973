#pragma once
// Error measures of model runs against a reference run (paper Fig. 2–3, docs/validation.md): per
// channel, the RMS and the largest absolute difference, each also as a fraction of the
// reference's peak, with the other run interpolated linearly onto the reference's times.

#include <map>
#include <string>
#include <vector>

#include "steercal/dynamics/vehicle/simulation.hpp"

namespace steercal::calibration {

/// The paper's channels, and the steering-wheel torque: a driver feels it, so it is as much
/// a target as ay.
inline constexpr const char* kComparedChannels[] = {"ay_mps2",         "yaw_rate_radps",
                                                    "roll_rate_radps", "roll_rad",
                                                    "sideslip_rad",    "steering_wheel_torque_nm"};

struct ChannelComparison {
  std::string channel;
  double rms = 0.0, max_abs = 0.0, reference_peak = 0.0;
  double steady_model = 0.0, steady_reference = 0.0;  // means over the last 20 % of the run
};

struct Comparison {
  std::string reference;
  std::map<std::string, std::vector<ChannelComparison>>
      models;  // by model, in kComparedChannels order
};

/// v(t) by linear interpolation in a run's samples (t increasing), held at the ends.
double sampleAt(const std::vector<double>& t, const std::vector<double>& v, double at);

Comparison compareRuns(const std::map<std::string, dynamics::SimulationResult>& runs,
                       const std::string& reference);
std::string comparisonMarkdown(const Comparison& comparison, const std::string& title);

}  // namespace steercal::calibration

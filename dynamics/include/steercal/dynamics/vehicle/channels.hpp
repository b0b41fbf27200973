#pragma once
// The output channels of a vehicle run (paper Fig. 2–3): one table of name, unit,
// description and extractor, in CSV column order. The CSV header, the rows of every model
// (ours, the linear model, the Simbody peer) and the channel documentation
// (`steercal simulate --list-channels`) all come from it. A producer fills a ChannelSample;
// channelRow() reads it through the table.
//
// To add a channel: a field of ChannelSample, a row of the table in channels.cpp, and the
// producers that have the quantity fill it (the others leave it 0).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace steercal::dynamics {

/// One sample of a run. Chassis body axes unless said otherwise; wheels in kWheelPositions
/// order (fl, fr, rl, rr).
struct ChannelSample {
  double t_s = 0.0;
  double ay_mps2 = 0.0, ax_mps2 = 0.0;                 // the chassis's centre of mass
  double yaw_rate_radps = 0.0, roll_rate_radps = 0.0;  // ω_z, ω_x of the chassis
  double roll_rad = 0.0, pitch_rad = 0.0;              // φ, θ of the chassis
  double sideslip_rad = 0.0, speed_mps = 0.0;          // of the chassis's centre of mass
  double rack_m = 0.0;
  double delta_fl_rad = 0.0, delta_fr_rad = 0.0;  // road wheels' steer, to the chassis
  std::array<double, 4> fx_n{}, fy_n{}, fz_n{};   // tyre forces
  std::array<double, 4> travel_m{};               // wheel travel from design
  // The steering system, angle mode: the drive's force on the rack, and at the steering
  // wheel the angle and the torque the driver must apply to hold that motion.
  double rack_force_n = 0.0;
  double steering_wheel_angle_rad = 0.0, steering_wheel_torque_nm = 0.0;
  double pinion_angle_rad = 0.0;
  // The driver's pedals and the powertrain.
  double throttle = 0.0, brake = 0.0;  // fractions of full travel
  double engine_speed_rpm = 0.0;
  double gear = 0.0;                        // 1 first, 0 neutral, -1 reverse
  std::array<double, 4> drive_torque_nm{};  // the powertrain's, about each wheel's spin axis
};

struct Channel {
  const char* name;         // the CSV column's name
  const char* unit;         // SI
  const char* description;  // for the documentation
  double (*extract)(const ChannelSample&);
};

inline constexpr std::size_t kChannelCount = 40;

/// The channels, in CSV column order.
const std::array<Channel, kChannelCount>& channelTable();

/// The channels' names, in CSV column order.
std::vector<std::string> simulationChannels();

/// A sample as a CSV row, in the table's order.
std::vector<double> channelRow(const ChannelSample& sample);

/// The table as Markdown (channel, unit, description), for the documentation.
std::string channelTableMarkdown();

}  // namespace steercal::dynamics

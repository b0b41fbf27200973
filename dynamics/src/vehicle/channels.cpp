#include "steercal/dynamics/vehicle/channels.hpp"

namespace steercal::dynamics {
namespace {

using Sample = ChannelSample;

template <std::size_t wheel>
double fx(const Sample& s) {
  return s.fx_n[wheel];
}
template <std::size_t wheel>
double fy(const Sample& s) {
  return s.fy_n[wheel];
}
template <std::size_t wheel>
double fz(const Sample& s) {
  return s.fz_n[wheel];
}
template <std::size_t wheel>
double travel(const Sample& s) {
  return s.travel_m[wheel];
}
template <std::size_t wheel>
double driveTorque(const Sample& s) {
  return s.drive_torque_nm[wheel];
}

constexpr const char* kFx = "longitudinal tyre force, along the wheel's heading (road plane)";
constexpr const char* kFy = "lateral tyre force, across the wheel's heading (road plane)";
constexpr const char* kFz = "tyre normal load";
constexpr const char* kFrontTravel =
    "wheel travel: LCA_U's height change from design, chassis axes";
constexpr const char* kDriveTorque =
    "the powertrain's torque on the wheel about its spin axis (an open differential's half)";
constexpr const char* kRearTravel =
    "wheel travel: the wheel centre's height change from design, chassis axes";

constexpr std::array<Channel, kChannelCount> kChannels = {{
    {"t_s", "s", "time", [](const Sample& s) { return s.t_s; }},
    {"ay_mps2", "m/s²", "lateral acceleration of the chassis's centre of mass, chassis axes",
     [](const Sample& s) { return s.ay_mps2; }},
    {"yaw_rate_radps", "rad/s", "yaw rate, ω_z of the chassis, chassis axes",
     [](const Sample& s) { return s.yaw_rate_radps; }},
    {"roll_rate_radps", "rad/s", "roll rate, ω_x of the chassis, chassis axes",
     [](const Sample& s) { return s.roll_rate_radps; }},
    {"roll_rad", "rad", "roll angle φ of the chassis", [](const Sample& s) { return s.roll_rad; }},
    {"sideslip_rad", "rad",
     "sideslip atan2(v_y, v_x) of the chassis's centre of mass, chassis axes",
     [](const Sample& s) { return s.sideslip_rad; }},
    {"speed_mps", "m/s", "speed of the chassis's centre of mass",
     [](const Sample& s) { return s.speed_mps; }},
    {"rack_m", "m", "rack displacement r from centre, positive to the left",
     [](const Sample& s) { return s.rack_m; }},
    {"delta_fl_rad", "rad", "steer angle of the front-left road wheel relative to the chassis",
     [](const Sample& s) { return s.delta_fl_rad; }},
    {"delta_fr_rad", "rad", "steer angle of the front-right road wheel relative to the chassis",
     [](const Sample& s) { return s.delta_fr_rad; }},
    {"ax_mps2", "m/s²", "longitudinal acceleration of the chassis's centre of mass, chassis axes",
     [](const Sample& s) { return s.ax_mps2; }},
    {"pitch_rad", "rad", "pitch angle θ of the chassis",
     [](const Sample& s) { return s.pitch_rad; }},
    {"fx_fl_n", "N", kFx, fx<0>},
    {"fy_fl_n", "N", kFy, fy<0>},
    {"fz_fl_n", "N", kFz, fz<0>},
    {"fx_fr_n", "N", kFx, fx<1>},
    {"fy_fr_n", "N", kFy, fy<1>},
    {"fz_fr_n", "N", kFz, fz<1>},
    {"fx_rl_n", "N", kFx, fx<2>},
    {"fy_rl_n", "N", kFy, fy<2>},
    {"fz_rl_n", "N", kFz, fz<2>},
    {"fx_rr_n", "N", kFx, fx<3>},
    {"fy_rr_n", "N", kFy, fy<3>},
    {"fz_rr_n", "N", kFz, fz<3>},
    {"travel_fl_m", "m", kFrontTravel, travel<0>},
    {"travel_fr_m", "m", kFrontTravel, travel<1>},
    {"travel_rl_m", "m", kRearTravel, travel<2>},
    {"travel_rr_m", "m", kRearTravel, travel<3>},
    {"rack_force_n", "N",
     "the steering drive's force on the rack along +y (left): what holds the rack on its "
     "prescribed motion against the tie rods and its own inertia",
     [](const Sample& s) { return s.rack_force_n; }},
    {"steering_wheel_angle_rad", "rad",
     "steering-wheel angle, positive to the left: r over the rack–pinion gain",
     [](const Sample& s) { return s.steering_wheel_angle_rad; }},
    {"steering_wheel_torque_nm", "N·m",
     "the torque the driver applies to the steering wheel to hold its motion (the rack force "
     "through the gear), positive to the left",
     [](const Sample& s) { return s.steering_wheel_torque_nm; }},
    {"pinion_angle_rad", "rad",
     "pinion angle, positive to the left; the steering wheel's while the column is rigid",
     [](const Sample& s) { return s.pinion_angle_rad; }},
    {"throttle", "1", "throttle input, a fraction of full travel",
     [](const Sample& s) { return s.throttle; }},
    {"brake", "1", "brake input, a fraction of full travel",
     [](const Sample& s) { return s.brake; }},
    {"engine_speed_rpm", "rpm", "engine speed (with a throttle input; 0 otherwise)",
     [](const Sample& s) { return s.engine_speed_rpm; }},
    {"gear", "1", "engaged gear: 1 first, 0 neutral, -1 reverse (with a throttle input)",
     [](const Sample& s) { return s.gear; }},
    {"drive_torque_fl_nm", "N·m", kDriveTorque, driveTorque<0>},
    {"drive_torque_fr_nm", "N·m", kDriveTorque, driveTorque<1>},
    {"drive_torque_rl_nm", "N·m", kDriveTorque, driveTorque<2>},
    {"drive_torque_rr_nm", "N·m", kDriveTorque, driveTorque<3>},
}};

}  // namespace

const std::array<Channel, kChannelCount>& channelTable() {
  return kChannels;
}

std::vector<std::string> simulationChannels() {
  std::vector<std::string> names;
  names.reserve(kChannels.size());
  for (const Channel& c : kChannels) names.emplace_back(c.name);
  return names;
}

std::vector<double> channelRow(const ChannelSample& sample) {
  std::vector<double> row;
  row.reserve(kChannels.size());
  for (const Channel& c : kChannels) row.push_back(c.extract(sample));
  return row;
}

std::string channelTableMarkdown() {
  std::string md = "| channel | unit | description |\n|---|---|---|\n";
  for (const Channel& c : kChannels)
    md += std::string("| `") + c.name + "` | " + c.unit + " | " + c.description + " |\n";
  return md;
}

}  // namespace steercal::dynamics

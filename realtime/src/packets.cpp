#include "steercal/realtime/packets.hpp"

#include <fmt/format.h>

#include <bit>
#include <cmath>

namespace steercal::realtime {
namespace {

// Little-endian whatever the host: byte by byte.
void put(std::uint8_t* at, std::uint64_t value, int bytes) {
  for (int b = 0; b < bytes; ++b) at[b] = static_cast<std::uint8_t>(value >> (8 * b));
}

std::uint64_t get(const std::uint8_t* at, int bytes) {
  std::uint64_t value = 0;
  for (int b = 0; b < bytes; ++b) value |= static_cast<std::uint64_t>(at[b]) << (8 * b);
  return value;
}

void putDouble(std::uint8_t* at, double value) {
  put(at, std::bit_cast<std::uint64_t>(value), 8);
}

double getDouble(const std::uint8_t* at) {
  return std::bit_cast<double>(get(at, 8));
}

}  // namespace

std::array<std::uint8_t, kInputPacketSize> encodeInputPacket(const InputPacket& p) {
  std::array<std::uint8_t, kInputPacketSize> bytes{};
  put(&bytes[0], kInputPacketMagic, 4);
  put(&bytes[4], kInputPacketVersion, 2);
  bytes[6] = static_cast<std::uint8_t>(p.steering_kind);
  bytes[7] = static_cast<std::uint8_t>(static_cast<std::int8_t>(p.gear));
  put(&bytes[8], p.sequence, 8);
  put(&bytes[16], p.sender_time_ns, 8);
  putDouble(&bytes[24], p.steering);
  putDouble(&bytes[32], p.throttle);
  putDouble(&bytes[40], p.brake);
  return bytes;
}

std::string inputPacketSizeProblem(std::size_t size) {
  return fmt::format("{} bytes; an input packet has {}", size, kInputPacketSize);
}

DecodedInput decodeInputPacket(std::span<const std::uint8_t> bytes) {
  if (bytes.size() != kInputPacketSize) return {std::nullopt, inputPacketSizeProblem(bytes.size())};
  const std::uint8_t* b = bytes.data();
  if (get(b, 4) != kInputPacketMagic)
    return {std::nullopt,
            fmt::format("magic {:#010x}; expected {:#010x}", get(b, 4), kInputPacketMagic)};
  if (get(b + 4, 2) != kInputPacketVersion)
    return {std::nullopt, fmt::format("version {}; this build reads version {}", get(b + 4, 2),
                                      kInputPacketVersion)};
  if (b[6] > 1)
    return {std::nullopt, fmt::format("steering kind {}; expected 0 (angle) or 1 (torque)", b[6])};
  InputPacket p;
  p.steering_kind = static_cast<SteeringKind>(b[6]);
  p.gear = static_cast<std::int8_t>(b[7]);
  p.sequence = get(b + 8, 8);
  p.sender_time_ns = get(b + 16, 8);
  p.steering = getDouble(b + 24);
  p.throttle = getDouble(b + 32);
  p.brake = getDouble(b + 40);
  if (!std::isfinite(p.steering) || !std::isfinite(p.throttle) || !std::isfinite(p.brake))
    return {std::nullopt, "a value that is not a finite number"};
  if (!(p.throttle >= 0.0 && p.throttle <= 1.0) || !(p.brake >= 0.0 && p.brake <= 1.0))
    return {std::nullopt,
            fmt::format("throttle {:g}, brake {:g}; each must be within 0–1", p.throttle, p.brake)};
  if (p.gear != kGearAutomatic && (p.gear < -1 || p.gear > 20))
    return {std::nullopt,
            fmt::format("gear {}; expected -1, 0, 1–20 or {} (automatic)", p.gear, kGearAutomatic)};
  return {p, {}};
}

namespace {

using O = VehicleOutputs;

#define STEERCAL_WHEEL_FIELDS(k, tag)                                                              \
  OutputField{"wheel_" tag "_x", "m", "the " tag " wheel centre's x, ground frame",                \
              [](const O& o) { return o.wheels[k].centre_m[0]; }},                                 \
      OutputField{"wheel_" tag "_y", "m", "its y, ground frame",                                   \
                  [](const O& o) { return o.wheels[k].centre_m[1]; }},                             \
      OutputField{"wheel_" tag "_z", "m", "its z, ground frame",                                   \
                  [](const O& o) { return o.wheels[k].centre_m[2]; }},                             \
      OutputField{"wheel_" tag "_steer", "rad", "its steer to the chassis, + to the left",         \
                  [](const O& o) { return o.wheels[k].steer_rad; }},                               \
      OutputField{"wheel_" tag "_spin", "rad", "its spin angle, + rolling forward",                \
                  [](const O& o) { return o.wheels[k].spin_rad; }},                                \
      OutputField{"wheel_" tag "_spin_rate", "rad/s", "its spin rate",                             \
                  [](const O& o) { return o.wheels[k].spin_rate_radps; }},                         \
      OutputField{"wheel_" tag "_fx", "N", "the tyre's longitudinal force, road frame",            \
                  [](const O& o) { return o.wheels[k].fx_n; }},                                    \
      OutputField{"wheel_" tag "_fy", "N", "the tyre's lateral force, road frame",                 \
                  [](const O& o) { return o.wheels[k].fy_n; }},                                    \
      OutputField {                                                                                \
    "wheel_" tag "_fz", "N", "the tyre's normal load", [](const O& o) { return o.wheels[k].fz_n; } \
  }

const std::array<OutputField, kOutputFieldCount> kFields{{
    {"time", "s", "simulated time", [](const O& o) { return o.time_s; }},
    {"x", "m", "the chassis frame's origin's x, ground frame",
     [](const O& o) { return o.position_m[0]; }},
    {"y", "m", "its y", [](const O& o) { return o.position_m[1]; }},
    {"z", "m", "its z", [](const O& o) { return o.position_m[2]; }},
    {"roll", "rad", "R = Rz(yaw)·Ry(pitch)·Rx(roll)", [](const O& o) { return o.roll_rad; }},
    {"pitch", "rad", "the pitch", [](const O& o) { return o.pitch_rad; }},
    {"yaw", "rad", "the yaw, + to the left", [](const O& o) { return o.yaw_rad; }},
    {"vx", "m/s", "the chassis origin's velocity's x, chassis axes",
     [](const O& o) { return o.velocity_mps[0]; }},
    {"vy", "m/s", "its y", [](const O& o) { return o.velocity_mps[1]; }},
    {"vz", "m/s", "its z", [](const O& o) { return o.velocity_mps[2]; }},
    {"roll_rate", "rad/s", "the chassis's angular velocity's x, chassis axes",
     [](const O& o) { return o.angular_rate_radps[0]; }},
    {"pitch_rate", "rad/s", "its y", [](const O& o) { return o.angular_rate_radps[1]; }},
    {"yaw_rate", "rad/s", "its z", [](const O& o) { return o.angular_rate_radps[2]; }},
    {"cue_ax", "m/s²", "the acceleration at the cueing point, x, chassis axes",
     [](const O& o) { return o.cueing_acceleration_mps2[0]; }},
    {"cue_ay", "m/s²", "its y", [](const O& o) { return o.cueing_acceleration_mps2[1]; }},
    {"cue_az", "m/s²", "its z", [](const O& o) { return o.cueing_acceleration_mps2[2]; }},
    {"cue_fx", "m/s²", "the specific force there (acceleration − gravity), x, chassis axes",
     [](const O& o) { return o.cueing_specific_force_mps2[0]; }},
    {"cue_fy", "m/s²", "its y", [](const O& o) { return o.cueing_specific_force_mps2[1]; }},
    {"cue_fz", "m/s²", "its z; +9.81 at rest",
     [](const O& o) { return o.cueing_specific_force_mps2[2]; }},
    {"speed", "m/s", "the centre of mass's speed", [](const O& o) { return o.speed_mps; }},
    {"rack", "m", "the rack's displacement, + to the left", [](const O& o) { return o.rack_m; }},
    {"steering_wheel_angle", "rad", "+ as a positive rack",
     [](const O& o) { return o.steering_wheel_angle_rad; }},
    {"steering_feedback_torque", "N·m", "the torque on the driver's hands (force feedback)",
     [](const O& o) { return o.steering_feedback_torque_nm; }},
    {"engine_speed", "rpm", "0 without a powertrain",
     [](const O& o) { return o.engine_speed_rpm; }},
    {"gear", "", "engaged: 1… forward, 0 neutral, -1 reverse",
     [](const O& o) { return static_cast<double>(o.gear); }},
    STEERCAL_WHEEL_FIELDS(0, "fl"),
    STEERCAL_WHEEL_FIELDS(1, "fr"),
    STEERCAL_WHEEL_FIELDS(2, "rl"),
    STEERCAL_WHEEL_FIELDS(3, "rr"),
}};

#undef STEERCAL_WHEEL_FIELDS

}  // namespace

const std::array<OutputField, kOutputFieldCount>& outputPacketFields() {
  return kFields;
}

void encodeOutputPacket(std::uint64_t sequence, const VehicleOutputs& outputs,
                        std::array<std::uint8_t, kOutputPacketSize>& packet) {
  put(&packet[0], kOutputPacketMagic, 4);
  put(&packet[4], kOutputPacketVersion, 2);
  put(&packet[6], kOutputFieldCount, 2);
  put(&packet[8], sequence, 8);
  for (std::size_t k = 0; k < kOutputFieldCount; ++k)
    putDouble(&packet[kOutputPacketHeaderSize + 8 * k], kFields[k].extract(outputs));
}

std::string outputPacketMarkdown() {
  std::string text = "| field | offset | unit | description |\n|---|---|---|---|\n";
  for (std::size_t k = 0; k < kOutputFieldCount; ++k)
    text += fmt::format("| `{}` | {} | {} | {} |\n", kFields[k].name,
                        kOutputPacketHeaderSize + 8 * k, kFields[k].unit, kFields[k].description);
  return text;
}

}  // namespace steercal::realtime

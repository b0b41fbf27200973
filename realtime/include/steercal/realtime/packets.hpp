#pragma once
// The UDP packets of `steercal drive` (docs/realtime.md, "Packets"): the driver's inputs in,
// the vehicle's state out. Both are little-endian, fixed-size, and open with a magic number
// and a version, so that a receiver can refuse what is not for it; each carries a sequence
// number, so that a receiver can drop duplicates and packets that arrive out of order.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "steercal/realtime/live_vehicle.hpp"

namespace steercal::realtime {

/// The input packet, version 1: 48 bytes.
///   0  u32  magic 0x4E494353 ("SCIN" in byte order)
///   4  u16  version, 1
///   6  u8   steering kind: 0 steering-wheel angle (rad), 1 steering-wheel torque (N·m)
///   7  i8   gear: -1 reverse, 0 neutral, 1… forward, 127 automatic
///   8  u64  sequence number, increasing by any amount from packet to packet
///  16  u64  the sender's timestamp, ns (any clock; recorded, not used to schedule)
///  24  f64  steering, in the kind's unit
///  32  f64  throttle, 0–1
///  40  f64  brake, 0–1
inline constexpr std::uint32_t kInputPacketMagic = 0x4E494353;
inline constexpr std::uint16_t kInputPacketVersion = 1;
inline constexpr std::size_t kInputPacketSize = 48;

enum class SteeringKind : std::uint8_t { Angle = 0, Torque = 1 };

struct InputPacket {
  SteeringKind steering_kind = SteeringKind::Angle;
  int gear = kGearAutomatic;
  std::uint64_t sequence = 0;
  std::uint64_t sender_time_ns = 0;
  double steering = 0.0, throttle = 0.0, brake = 0.0;
};

std::array<std::uint8_t, kInputPacketSize> encodeInputPacket(const InputPacket& packet);

/// The packet, or the rule it breaks: its size, magic, version, steering kind, a value that
/// is not finite, a pedal outside 0–1, or a gear that is none of the above.
struct DecodedInput {
  std::optional<InputPacket> packet;
  std::string problem;
};
DecodedInput decodeInputPacket(std::span<const std::uint8_t> bytes);
/// The rule a datagram of `size` bytes breaks: "N bytes; an input packet has 48".
std::string inputPacketSizeProblem(std::size_t size);

/// The output packet, version 1: a 16-byte header and outputPacketFields()'s values as f64,
/// in its order.
///   0  u32  magic 0x54554F53 ("SOUT" in byte order)
///   4  u16  version, 1
///   6  u16  the number of f64 fields that follow
///   8  u64  sequence number: 0 for the first packet of a run, then 1, 2, …
///  16  f64… the fields
inline constexpr std::uint32_t kOutputPacketMagic = 0x54554F53;
inline constexpr std::uint16_t kOutputPacketVersion = 1;
inline constexpr std::size_t kOutputPacketHeaderSize = 16;

struct OutputField {
  const char* name;
  const char* unit;
  const char* description;
  double (*extract)(const VehicleOutputs&);
};
inline constexpr std::size_t kOutputFieldCount = 61;
const std::array<OutputField, kOutputFieldCount>& outputPacketFields();
inline constexpr std::size_t kOutputPacketSize = kOutputPacketHeaderSize + 8 * kOutputFieldCount;

void encodeOutputPacket(std::uint64_t sequence, const VehicleOutputs& outputs,
                        std::array<std::uint8_t, kOutputPacketSize>& packet);

/// The fields as a Markdown table (field, offset, unit, description), for the documentation.
std::string outputPacketMarkdown();

}  // namespace steercal::realtime

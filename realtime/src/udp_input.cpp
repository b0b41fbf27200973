#include "steercal/realtime/udp_input.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>

namespace steercal::realtime {
namespace {

// Bounded work per step: a flood is read a step at a time, the latest kept.
constexpr int kMaxDatagramsPerStep = 256;

const char* kindName(SteeringKind kind) {
  return kind == SteeringKind::Angle ? "angle" : "torque";
}

}  // namespace

UdpInput::UdpInput(const UdpEndpoint& local, SteeringKind expected, double timeout_s)
    : socket_(UdpSocket::bound(local)),
      expected_(expected),
      timeout_ns_(static_cast<std::int64_t>(std::llround(timeout_s * 1e9))) {}

void UdpInput::consider(std::span<const std::uint8_t> bytes, long size, std::int64_t now_ns) {
  ++counts_.received;
  DecodedInput decoded = size > static_cast<long>(bytes.size())
                             ? DecodedInput{std::nullopt, fmt::format("{} bytes; an input "
                                                                      "packet has {}",
                                                                      size, kInputPacketSize)}
                             : decodeInputPacket(bytes.first(static_cast<std::size_t>(size)));
  if (decoded.packet && decoded.packet->steering_kind != expected_)
    decoded = {std::nullopt,
               fmt::format("steering kind {}; this run is steered by {}",
                           kindName(decoded.packet->steering_kind), kindName(expected_))};
  if (!decoded.packet) {
    ++counts_.malformed;
    last_problem_ = std::move(decoded.problem);
    return;
  }
  if (!safe_ && last_sequence_ && decoded.packet->sequence <= *last_sequence_) {
    ++counts_.dropped;
    return;
  }
  ++counts_.accepted;
  latest_ = *decoded.packet;
  last_sequence_ = latest_.sequence;
  last_taken_ns_ = now_ns;
  taken_any_ = true;
  safe_ = false;
}

DriverControls UdpInput::sample(double, std::int64_t now_ns, int) {
  std::array<std::uint8_t, kInputPacketSize + 1> buffer{};
  for (int k = 0; k < kMaxDatagramsPerStep; ++k) {
    const long size = socket_.receive(buffer);
    if (size < 0) break;
    consider(buffer, size, now_ns);
  }
  const bool was_safe = safe_;
  safe_ = !taken_any_ || now_ns - last_taken_ns_ > timeout_ns_;
  if (safe_ && !was_safe) ++counts_.timeouts;
  if (safe_) return {latest_.steering, 0.0, kSafeStateBrake, latest_.gear};
  return {latest_.steering, latest_.throttle, latest_.brake, latest_.gear};
}

std::string UdpInput::status() const {
  return fmt::format("udp {} taken, {} dropped, {} malformed{}", counts_.accepted, counts_.dropped,
                     counts_.malformed,
                     safe_ ? (taken_any_ ? ", TIMEOUT: safe state" : ", waiting: safe state") : "");
}

}  // namespace steercal::realtime

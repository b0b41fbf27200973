#include "steercal/realtime/udp_input.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <stdexcept>

namespace steercal::realtime {
namespace {

// Bounded work per step: a flood is read a step at a time, the latest kept.
constexpr int kMaxDatagramsPerStep = 256;

const char* kindName(SteeringKind kind) {
  return kind == SteeringKind::Angle ? "angle" : "torque";
}

std::int64_t timeoutNs(double timeout_s) {
  if (!(timeout_s >= 1e-6 && timeout_s <= 3600.0))
    throw std::invalid_argument(fmt::format(
        "--input-timeout {:g} s: expected from 1e-06 s to 3600 s (an hour without a packet is "
        "a sender that is gone)",
        timeout_s));
  return std::llround(timeout_s * 1e9);
}

}  // namespace

UdpInput::UdpInput(const UdpEndpoint& local, SteeringKind expected, double timeout_s,
                   int forward_gears)
    : socket_(UdpSocket::bound(local)),
      expected_(expected),
      timeout_ns_(timeoutNs(timeout_s)),
      forward_gears_(forward_gears) {}

void UdpInput::consider(std::span<const std::uint8_t> bytes, long size, std::int64_t now_ns) {
  ++counts_.received;
  // A datagram longer than the buffer is judged by its real size (MSG_TRUNC).
  DecodedInput decoded =
      size > static_cast<long>(bytes.size())
          ? DecodedInput{std::nullopt, inputPacketSizeProblem(static_cast<std::size_t>(size))}
          : decodeInputPacket(bytes.first(static_cast<std::size_t>(size)));
  if (decoded.packet && decoded.packet->steering_kind != expected_)
    decoded = {std::nullopt,
               fmt::format("steering kind {}; this run is steered by {}",
                           kindName(decoded.packet->steering_kind), kindName(expected_))};
  // Without a powertrain the gear is not used; with one it must be the gearbox's.
  if (decoded.packet && forward_gears_ > 0 && decoded.packet->gear != kGearAutomatic &&
      decoded.packet->gear > forward_gears_)
    decoded = {std::nullopt, fmt::format("gear {}; the gearbox has {} forward gears",
                                         decoded.packet->gear, forward_gears_)};
  if (!decoded.packet) {
    ++counts_.malformed;
    last_problem_ = std::move(decoded.problem);
    return;
  }
  const std::uint64_t sequence = decoded.packet->sequence;
  if (!safe_ && last_sequence_ && sequence != 0 && sequence <= *last_sequence_) {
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
  const DriverControls latest{latest_.steering, latest_.throttle, latest_.brake, latest_.gear};
  return safe_ ? safeStateFrom(latest) : latest;
}

std::string UdpInput::status() const {
  return fmt::format("udp {} taken, {} dropped, {} malformed{}", counts_.accepted, counts_.dropped,
                     counts_.malformed,
                     safe_ ? (taken_any_ ? ", TIMEOUT: safe state" : ", waiting: safe state") : "");
}

}  // namespace steercal::realtime

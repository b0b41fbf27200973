#pragma once
// The driver's inputs as UDP packets (packets.hpp; docs/realtime.md, "UDP input"). The
// latest packet wins: at each step the socket is drained, and a packet is taken only when
// its sequence number is above the last one taken, so duplicates and late arrivals are
// dropped. A malformed packet is counted and ignored: one that breaks the layout's rules, or
// asks for a gear the car's gearbox does not have. When no packet has been taken for the
// timeout, the inputs go to the safe state (input_source.hpp), and the next packet is taken
// whatever its sequence number; a packet numbered 0 is always taken, so that a sender that
// restarts from 0 is heard at once.

#include <optional>

#include "steercal/realtime/input_source.hpp"
#include "steercal/realtime/packets.hpp"
#include "steercal/realtime/udp_socket.hpp"

namespace steercal::realtime {

class UdpInput final : public InputSource {
 public:
  /// `forward_gears`: the gearbox's (0 without a powertrain, when the gear is not used).
  /// Throws std::invalid_argument unless the timeout is from 1 µs to an hour.
  UdpInput(const UdpEndpoint& local, SteeringKind expected, double timeout_s, int forward_gears);
  DriverControls sample(double t, std::int64_t now_ns, int engaged_gear) override;
  bool safeState() const override { return safe_; }
  std::string status() const override;
  InputCounters counters() const override { return counts_; }
  std::uint16_t port() const { return socket_.localPort(); }
  std::string lastProblem() const override { return last_problem_; }

 private:
  /// Takes the packet or counts why not.
  void consider(std::span<const std::uint8_t> bytes, long size, std::int64_t now_ns);

  UdpSocket socket_;
  SteeringKind expected_;
  std::int64_t timeout_ns_;
  int forward_gears_;
  std::optional<std::uint64_t> last_sequence_;
  std::int64_t last_taken_ns_ = 0;
  bool taken_any_ = false;
  bool safe_ = true;
  InputPacket latest_;
  InputCounters counts_;
  std::string last_problem_;
};

}  // namespace steercal::realtime

#pragma once
// A UDP socket for the loop (docs/realtime.md): IPv4, non-blocking, closed when destroyed.

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace steercal::realtime {

/// An IPv4 address and port, parsed from "ADDR:PORT" (ADDR dotted or "localhost").
struct UdpEndpoint {
  std::string address;
  std::uint16_t port = 0;
  /// Throws std::invalid_argument naming `what` (the option) and the rule.
  static UdpEndpoint parse(const std::string& text, const std::string& what);
  std::string text() const { return address + ":" + std::to_string(port); }
};

class UdpError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

class UdpSocket {
 public:
  /// A socket bound to `local` for receiving (port 0: any free port).
  static UdpSocket bound(const UdpEndpoint& local);
  /// A socket that sends to `remote`.
  static UdpSocket connected(const UdpEndpoint& remote);
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  /// One pending datagram into `buffer`: its size (a longer one is cut to the buffer and
  /// reported at its full size), or -1 when none is pending.
  long receive(std::span<std::uint8_t> buffer);
  /// Sends one datagram; false when the network refused it (no receiver yet, a full buffer),
  /// which a sender at a fixed rate counts and goes on.
  bool send(std::span<const std::uint8_t> bytes);
  /// The port it is bound to.
  std::uint16_t localPort() const;

 private:
  explicit UdpSocket(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace steercal::realtime

#include "steercal/realtime/udp_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <utility>

namespace steercal::realtime {
namespace {

sockaddr_in socketAddress(const UdpEndpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(e.port);
  const std::string host = e.address == "localhost" ? "127.0.0.1" : e.address;
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) != 1)
    throw UdpError("'" + e.address + "' is not an IPv4 address");
  return a;
}

int openSocket() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw UdpError(std::string("cannot open a UDP socket: ") + std::strerror(errno));
  return fd;
}

}  // namespace

UdpEndpoint UdpEndpoint::parse(const std::string& text, const std::string& what) {
  const auto colon = text.rfind(':');
  const auto rule = [&](const std::string& why) {
    return std::invalid_argument(
        fmt::format("{} '{}': {}; expected ADDR:PORT, such as 127.0.0.1:9870", what, text, why));
  };
  if (colon == std::string::npos || colon == 0) throw rule("no address and port");
  UdpEndpoint e;
  e.address = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  unsigned value = 0;
  const auto [end, error] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (error != std::errc{} || end != port.data() + port.size() || port.empty() || value > 65535)
    throw rule("the port must be a whole number from 0 to 65535");
  e.port = static_cast<std::uint16_t>(value);
  try {
    socketAddress(e);
  } catch (const UdpError& bad) {
    throw rule(bad.what());
  }
  return e;
}

UdpSocket UdpSocket::bound(const UdpEndpoint& local) {
  UdpSocket s(openSocket());
  const sockaddr_in a = socketAddress(local);
  if (::bind(s.fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    throw UdpError(fmt::format("cannot listen on udp:{}: {}", local.text(), std::strerror(errno)));
  return s;
}

UdpSocket UdpSocket::connected(const UdpEndpoint& remote) {
  UdpSocket s(openSocket());
  const sockaddr_in a = socketAddress(remote);
  if (::connect(s.fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    throw UdpError(fmt::format("cannot send to udp:{}: {}", remote.text(), std::strerror(errno)));
  return s;
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  std::swap(fd_, other.fd_);
  return *this;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

long UdpSocket::receive(std::span<std::uint8_t> buffer) {
  // MSG_TRUNC: the datagram's real length, so that an oversized one is seen as such.
  const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), MSG_TRUNC);
  return n < 0 ? -1 : static_cast<long>(n);
}

bool UdpSocket::send(std::span<const std::uint8_t> bytes) {
  return ::send(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT) ==
         static_cast<ssize_t>(bytes.size());
}

std::uint16_t UdpSocket::localPort() const {
  sockaddr_in a{};
  socklen_t size = sizeof a;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &size);
  return ntohs(a.sin_port);
}

}  // namespace steercal::realtime

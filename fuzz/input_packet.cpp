// libFuzzer harness of `steercal drive`'s UDP input packet (docs/realtime.md, "UDP input";
// docs/reliability.md#fuzzing): any bytes from the network. decodeInputPacket returns a
// packet or the rule it breaks and never throws; a packet it accepts must keep the layout's
// rules (std::abort otherwise) and encode back to the same bytes.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "steercal/realtime/packets.hpp"

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace steercal::realtime;
  const DecodedInput d = decodeInputPacket(std::span(data, size));
  require(d.packet.has_value() != !d.problem.empty());
  if (!d.packet) return 0;
  const InputPacket& p = *d.packet;
  require(size == kInputPacketSize);
  require(std::isfinite(p.steering) && p.throttle >= 0.0 && p.throttle <= 1.0 && p.brake >= 0.0 &&
          p.brake <= 1.0);
  require(p.gear == kGearAutomatic || (p.gear >= -1 && p.gear <= 20));
  const auto again = encodeInputPacket(p);
  for (std::size_t k = 0; k < kInputPacketSize; ++k) require(again[k] == data[k]);
  return 0;
}

// libFuzzer harness of the sweep-sidecar reader (docs/reliability.md#fuzzing). A
// SweepSidecarError is the reader's one way to refuse a file; anything else that escapes, a
// sanitizer report or a hang is a bug. A sidecar it accepts must round-trip through
// sweepSidecarText, as `steercal sweep` and `steercal fit` rely on.

#include "steercal/kinematics/sweep_sidecar.hpp"

#include "round_trip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace steercal;
  return fuzz::roundTrip<SweepSidecarError>(
      data, size,
      [](const std::string& text, const char* name) { return parseSweepSidecar(text, name); },
      [](const SweepSidecar& sidecar) { return sweepSidecarText(sidecar); });
}

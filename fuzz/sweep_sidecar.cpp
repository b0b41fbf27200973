// libFuzzer harness of the sweep-sidecar reader (docs/reliability.md#fuzzing). A
// SweepSidecarError is the reader's one way to refuse a file; anything else that escapes, a
// sanitizer report or a hang is a bug. A sidecar it accepts must round-trip: written with
// sweepSidecarText and read back, it gives the same text (std::abort otherwise), as
// `steercal sweep` and `steercal fit` rely on.

#include "steercal/kinematics/sweep_sidecar.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string written;
  try {
    written = steercal::sweepSidecarText(steercal::parseSweepSidecar(text, "fuzz.json"));
  } catch (const steercal::SweepSidecarError&) {
    return 0;
  }
  // Outside the try: the text steercal wrote must be one it reads.
  if (steercal::sweepSidecarText(steercal::parseSweepSidecar(written, "written.json")) != written)
    std::abort();
  return 0;
}

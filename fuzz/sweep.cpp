// libFuzzer harness of the sweep-table reader (docs/reliability.md#fuzzing). A SweepFileError
// is the reader's one way to refuse a table; anything else that escapes, a sanitizer report
// or a hang is a bug. A table it accepts must have one row per grid point and side, in its
// canonical place, and must round-trip: written with writeSweepCsv and read back, it gives
// the same text (std::abort otherwise).

#include "steercal/kinematics/sweep.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

namespace {

using steercal::SweepAxis;
using steercal::SweepResult;

void require(bool condition) {
  if (!condition) std::abort();
}

/// The row at a grid index holds that grid value (the reader's tolerance, axisFrom).
bool onAxis(const SweepAxis& axis, int index, double value) {
  return std::abs(axis.value(index) - value) <= 1e-12 * (1.0 + std::abs(axis.max - axis.min));
}

void checkPlaces(const SweepResult& result) {
  const steercal::SweepGrid& g = result.grid;
  require(result.points.size() == 2 * g.poseCount());
  for (steercal::Side side : steercal::kBothSides)
    for (int ir = 0; ir < g.rack.count; ++ir)
      for (int iz = 0; iz < g.height.count; ++iz)
        for (int iphi = 0; iphi < g.roll.count; ++iphi) {
          const steercal::SweepPoint& p = result.at(side, ir, iz, iphi);
          require(p.side == side && onAxis(g.rack, ir, p.rack) && onAxis(g.height, iz, p.height) &&
                  onAxis(g.roll, iphi, p.roll));
        }
}

std::string csvText(const SweepResult& result) {
  std::ostringstream out;
  steercal::writeSweepCsv(result, out);
  return out.str();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  SweepResult result;
  try {
    result = steercal::parseSweepCsv(text, "fuzz.csv");
  } catch (const steercal::SweepFileError&) {
    return 0;
  }
  checkPlaces(result);
  // Outside the try: the table steercal wrote must be one it reads.
  const std::string written = csvText(result);
  require(csvText(steercal::parseSweepCsv(written, "written.csv")) == written);
  return 0;
}

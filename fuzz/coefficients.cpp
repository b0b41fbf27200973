// libFuzzer harness of the coefficient-file reader (docs/reliability.md#fuzzing). A
// CoefficientFileError is the reader's one way to refuse a file; anything else that escapes,
// a sanitizer report or a hang is a bug. A file it accepts must round-trip through
// coefficientFileText, as writeCoefficientFile relies on.

#include "round_trip.hpp"
#include "steercal/fit/coefficient_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace steercal::fit;
  return steercal::fuzz::roundTrip<CoefficientFileError>(
      data, size,
      [](const std::string& text, const char* name) { return parseCoefficientFile(text, name); },
      [](const CoefficientFile& file) { return coefficientFileText(file); });
}

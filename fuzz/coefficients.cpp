// libFuzzer harness of the coefficient-file reader (docs/reliability.md#fuzzing). A
// CoefficientFileError is the reader's one way to refuse a file; anything else that escapes,
// a sanitizer report or a hang is a bug. A file it accepts must round-trip: written with
// coefficientFileText and read back, it gives the same text (std::abort otherwise), as
// writeCoefficientFile relies on.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "steercal/fit/coefficient_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using steercal::fit::coefficientFileText;
  using steercal::fit::parseCoefficientFile;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string written;
  try {
    written = coefficientFileText(parseCoefficientFile(text, "fuzz.json"));
  } catch (const steercal::fit::CoefficientFileError&) {
    return 0;
  }
  // Outside the try: the text steercal wrote must be one it reads.
  if (coefficientFileText(parseCoefficientFile(written, "written.json")) != written) std::abort();
  return 0;
}

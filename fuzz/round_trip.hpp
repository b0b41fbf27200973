#pragma once
// The shared body of the harnesses whose check is a round trip (docs/reliability.md#fuzzing):
// `parse` refuses an input only by throwing Error; an input it accepts, written with `write`
// and read back, must give the same text (std::abort otherwise), as the program relies on
// when it rewrites its own files.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace steercal::fuzz {

template <typename Error, typename Parse, typename Write>
int roundTrip(const std::uint8_t* data, std::size_t size, Parse parse, Write write) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string written;
  try {
    written = write(parse(text, "fuzz.json"));
  } catch (const Error&) {
    return 0;
  }
  // Outside the try: the text steercal wrote must be one it reads.
  if (write(parse(written, "written.json")) != written) std::abort();
  return 0;
}

}  // namespace steercal::fuzz

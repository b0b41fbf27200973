// libFuzzer harness of the pipeline-state reader (docs/reliability.md#fuzzing), which
// `steercal pipeline` runs on DIR/pipeline.json to decide what to skip. A PipelineStateError
// is the reader's one way to refuse a file; anything else that escapes, a sanitizer report or
// a hang is a bug. A state it accepts must round-trip: written with pipelineStateText and read
// back, it gives the same text (std::abort otherwise).

#include "steercal/pipeline_state.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using steercal::cli::parsePipelineState;
  using steercal::cli::pipelineStateText;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string written;
  try {
    written = pipelineStateText(parsePipelineState(text, "fuzz.json"));
  } catch (const steercal::cli::PipelineStateError&) {
    return 0;
  }
  // Outside the try: the text steercal wrote must be one it reads.
  if (pipelineStateText(parsePipelineState(written, "written.json")) != written) std::abort();
  return 0;
}

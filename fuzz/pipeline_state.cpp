// libFuzzer harness of the pipeline-state reader (docs/reliability.md#fuzzing), which
// `steercal pipeline` runs on DIR/pipeline.json to decide what to skip. A PipelineStateError
// is the reader's one way to refuse a file; anything else that escapes, a sanitizer report or
// a hang is a bug. A state it accepts must round-trip through pipelineStateText.

#include "steercal/pipeline_state.hpp"

#include "round_trip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace steercal::cli;
  return steercal::fuzz::roundTrip<PipelineStateError>(
      data, size,
      [](const std::string& text, const char* name) { return parsePipelineState(text, name); },
      [](const PipelineState& state) { return pipelineStateText(state); });
}

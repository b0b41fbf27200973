#pragma once
// The pipeline's state, DIR/pipeline.json (schema `steercal.pipeline/1`): for each stage that
// completed, the key it ran under, its command, its time and the SHA-256 of each output.
// `steercal pipeline` writes it after every stage and reads it to skip what is up to date.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "steercal/common/input_error.hpp"

namespace steercal::cli {

inline constexpr const char* kPipelineSchema = "steercal.pipeline/1";

struct PipelineStageState {
  std::string key;      // SHA-256 of the command, the program and the inputs' contents
  std::string command;  // as the report shows it
  double seconds = 0.0;
  std::map<std::string, std::string> outputs;  // path → SHA-256 of its contents
};

struct PipelineState {
  std::map<std::string, PipelineStageState> stages;  // by stage name
};

void to_json(nlohmann::json& json, const PipelineStageState& stage);
void to_json(nlohmann::json& json, const PipelineState& state);

class PipelineStateError : public InputFileError {
 public:
  PipelineStateError(std::string file, std::vector<std::string> problems)
      : InputFileError("pipeline state", std::move(file), std::move(problems)) {}
};

/// The file's text.
std::string pipelineStateText(const PipelineState& state);
/// Throws PipelineStateError listing every problem of the file.
PipelineState parsePipelineState(const std::string& text, const std::string& source);

}  // namespace steercal::cli

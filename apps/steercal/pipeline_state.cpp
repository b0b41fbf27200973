#include "steercal/pipeline_state.hpp"

#include "steercal/common/json_input.hpp"

namespace steercal::cli {

void to_json(nlohmann::json& json, const PipelineStageState& stage) {
  json = {{"key", stage.key},
          {"command", stage.command},
          {"seconds", stage.seconds},
          {"outputs", stage.outputs}};
}

void to_json(nlohmann::json& json, const PipelineState& state) {
  json = {{"schema", kPipelineSchema}, {"stages", state.stages}};
}

std::string pipelineStateText(const PipelineState& state) {
  return nlohmann::json(state).dump(2) + "\n";
}

PipelineState parsePipelineState(const std::string& text, const std::string& source) {
  InputProblems problems(source);
  JsonReader reader(problems);
  JsonObject doc = reader.document<PipelineStateError>(text, kPipelineSchema,
                                                       std::string("'") + kPipelineSchema + "'");
  PipelineState state;
  JsonObject stages = doc.object("stages");
  if (const InputJson* all = doc.value("stages"); stages.present()) {
    for (const auto& [name, x] : all->items()) {
      JsonObject stage = stages.object(name);
      PipelineStageState s;
      const auto key = stage.text("key"), command = stage.text("command");
      const auto seconds = stage.number("seconds");
      const auto outputs = stage.namedTexts("outputs");
      stage.rejectUnknownKeys();
      if (key && command && seconds && outputs)
        state.stages[name] = {*key, *command, *seconds, *outputs};
    }
  }
  doc.rejectUnknownKeys();
  problems.throwIfAny<PipelineStateError>();
  return state;
}

}  // namespace steercal::cli

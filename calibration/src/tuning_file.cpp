#include "steercal/calibration/tuning_file.hpp"

#include "steercal/common/json_optional.hpp"

namespace steercal::calibration {

TuningEvaluationRecord tuningEvaluationRecord(const std::vector<dynamics::Maneuver>& maneuvers,
                                              const Evaluation& e) {
  TuningEvaluationRecord record;
  if (!e.failed) record.objective = e.objective;
  for (std::size_t k = 0; k < maneuvers.size(); ++k) {
    TuningCaseRecord c{maneuvers[k].name, std::nullopt, {}, 0.0, 0.0};
    if (!e.failures[k].empty()) {
      c.failed = e.failures[k];
    } else {
      for (std::size_t channel = 0; channel < kTunedChannels.size(); ++channel)
        c.rms_over_peak[kTunedChannels[channel]] = e.cases[k].rms_over_peak[channel];
      c.weighted = e.cases[k].weighted;
      c.oscillation = e.cases[k].oscillation;
    }
    record.cases.push_back(std::move(c));
  }
  return record;
}

TuningFile tuningFile(const TuningResult& result, TuningAlgorithm algorithm,
                      const std::vector<dynamics::Maneuver>& training,
                      const std::vector<dynamics::Maneuver>& holdout) {
  TuningFile file;
  file.algorithm = tuningAlgorithmName(algorithm);
  file.evaluations = result.evaluations;
  file.termination = result.termination;
  file.seconds = result.seconds;
  for (std::size_t k = 0; k < result.parameter_names.size(); ++k)
    file.parameters[result.parameter_names[k]] = {result.before[k], result.after[k]};
  file.on_bounds = result.on_bounds;
  file.active_constraints = result.active_constraints;
  file.training = {tuningEvaluationRecord(training, result.untuned),
                   tuningEvaluationRecord(training, result.tuned)};
  if (!holdout.empty())
    file.holdout = {tuningEvaluationRecord(holdout, result.holdout_untuned),
                    tuningEvaluationRecord(holdout, result.holdout_tuned)};
  return file;
}

void to_json(nlohmann::json& json, const TuningCaseRecord& c) {
  if (c.failed) {
    json = {{"maneuver", c.maneuver}, {"failed", *c.failed}};
    return;
  }
  json = {{"maneuver", c.maneuver},
          {"rms_over_peak", c.rms_over_peak},
          {"weighted", c.weighted},
          {"oscillation", c.oscillation}};
}

void from_json(const nlohmann::json& json, TuningCaseRecord& c) {
  c = {};
  json.at("maneuver").get_to(c.maneuver);
  if (json.contains("failed")) {
    c.failed = json.at("failed").get<std::string>();
    return;
  }
  json.at("rms_over_peak").get_to(c.rms_over_peak);
  json.at("weighted").get_to(c.weighted);
  json.at("oscillation").get_to(c.oscillation);
}

void to_json(nlohmann::json& json, const TuningEvaluationRecord& e) {
  json = {{"objective", e.objective ? nlohmann::json(*e.objective) : nlohmann::json(nullptr)},
          {"cases", e.cases}};
}

void from_json(const nlohmann::json& json, TuningEvaluationRecord& e) {
  e.objective = optionalValue<double>(json.at("objective"));
  json.at("cases").get_to(e.cases);
}

void to_json(nlohmann::json& json, const TuningFile& file) {
  json = {{"algorithm", file.algorithm},
          {"evaluations", file.evaluations},
          {"termination", file.termination},
          {"seconds", file.seconds},
          {"parameters", file.parameters},
          {"on_bounds", file.on_bounds},
          {"active_constraints", file.active_constraints},
          {"training", file.training}};
  if (file.holdout) json["holdout"] = *file.holdout;
}

void from_json(const nlohmann::json& json, TuningFile& file) {
  json.at("algorithm").get_to(file.algorithm);
  json.at("evaluations").get_to(file.evaluations);
  json.at("termination").get_to(file.termination);
  json.at("seconds").get_to(file.seconds);
  json.at("parameters").get_to(file.parameters);
  // Absent from files written before the tuning was constrained.
  file.on_bounds = optionalMember<std::vector<std::string>>(json, "on_bounds")
                       .value_or(std::vector<std::string>{});
  file.active_constraints = optionalMember<std::vector<std::string>>(json, "active_constraints")
                                .value_or(std::vector<std::string>{});
  json.at("training").get_to(file.training);
  file.holdout = optionalMember<TuningSetRecord>(json, "holdout");
}

}  // namespace steercal::calibration

#include "steercal/calibration/comparison_file.hpp"

#include <nlohmann/json.hpp>

#include "steercal/common/json_optional.hpp"

namespace steercal::calibration {

ComparisonFile comparisonFile(const Comparison& comparison, const dynamics::Maneuver& maneuver) {
  ComparisonFile file{maneuver.source, comparison.reference, {}};
  for (const auto& [model, channels] : comparison.models)
    for (const ChannelComparison& e : channels) {
      ChannelErrorRecord& r = file.models[model][e.channel];
      r = {e.rms, e.max_abs, e.reference_peak, std::nullopt, e.steady_model, e.steady_reference};
      if (e.reference_peak > 0.0) r.rms_over_peak = e.rms / e.reference_peak;
    }
  return file;
}

void to_json(nlohmann::json& json, const ChannelErrorRecord& r) {
  json = {{"rms", r.rms},
          {"rms_over_peak",
           r.rms_over_peak ? nlohmann::json(*r.rms_over_peak) : nlohmann::json(nullptr)},
          {"max_abs", r.max_abs},
          {"reference_peak", r.reference_peak},
          {"steady_model", r.steady_model},
          {"steady_reference", r.steady_reference}};
}

void from_json(const nlohmann::json& json, ChannelErrorRecord& r) {
  json.at("rms").get_to(r.rms);
  json.at("max_abs").get_to(r.max_abs);
  json.at("reference_peak").get_to(r.reference_peak);
  json.at("steady_model").get_to(r.steady_model);
  json.at("steady_reference").get_to(r.steady_reference);
  r.rms_over_peak = optionalValue<double>(json.at("rms_over_peak"));
}

void to_json(nlohmann::json& json, const ComparisonFile& file) {
  json = {{"maneuver", file.maneuver},
          {"reference", file.reference},
          {"models", nlohmann::json::object()}};
  for (const auto& [model, channels] : file.models) json["models"][model] = channels;
}

void from_json(const nlohmann::json& json, ComparisonFile& file) {
  json.at("maneuver").get_to(file.maneuver);
  json.at("reference").get_to(file.reference);
  json.at("models").get_to(file.models);
}

}  // namespace steercal::calibration

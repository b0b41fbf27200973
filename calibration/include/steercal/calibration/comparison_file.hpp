#pragma once
// comparison.json, written by `steercal compare` and read by the pipeline's report: the
// error measures of comparison.hpp per model and channel, with the maneuver and the
// reference model. One struct for the writer and the reader.

#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

#include "steercal/calibration/comparison.hpp"

namespace steercal::calibration {

struct ChannelErrorRecord {
  double rms = 0.0, max_abs = 0.0, reference_peak = 0.0;
  std::optional<double> rms_over_peak;  // none (null) where the reference's peak is 0
  double steady_model = 0.0, steady_reference = 0.0;
};

struct ComparisonFile {
  std::string maneuver;                                                     // the maneuver file
  std::string reference;                                                    // the reference model
  std::map<std::string, std::map<std::string, ChannelErrorRecord>> models;  // model → channel
};

ComparisonFile comparisonFile(const Comparison& comparison, const dynamics::Maneuver& maneuver);

void to_json(nlohmann::json& json, const ChannelErrorRecord& record);
void from_json(const nlohmann::json& json, ChannelErrorRecord& record);
void to_json(nlohmann::json& json, const ComparisonFile& file);
void from_json(const nlohmann::json& json, ComparisonFile& file);

}  // namespace steercal::calibration

#pragma once
// tuning.json, written by `steercal tune` and read by the pipeline's report: the algorithm,
// the scale factors before and after, and each maneuver's errors untuned and tuned, on the
// training set and on the held-out maneuvers. One struct for the writer and the reader.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "steercal/calibration/tuning.hpp"

namespace steercal::calibration {

struct TuningCaseRecord {
  std::string maneuver;
  std::optional<std::string> failed;            // why the run stopped; then no numbers
  std::map<std::string, double> rms_over_peak;  // by kTunedChannels name
  double weighted = 0.0, oscillation = 0.0;
};

struct TuningEvaluationRecord {
  std::optional<double> objective;  // none (null) when a run failed
  std::vector<TuningCaseRecord> cases;
};

struct TuningSetRecord {
  TuningEvaluationRecord untuned, tuned;
};

struct TuningParameterRecord {
  double before = 0.0, after = 0.0;
};

struct TuningFile {
  std::string algorithm;
  int evaluations = 0;
  std::string termination;
  double seconds = 0.0;
  std::map<std::string, TuningParameterRecord> parameters;
  std::vector<std::string> on_bounds;           // parameters that ended on a bound
  std::vector<std::string> active_constraints;  // the guarded errors at their untuned value
  TuningSetRecord training;
  std::optional<TuningSetRecord> holdout;  // when there are held-out maneuvers
};

/// One evaluation of Model 4 on the maneuvers, as recorded.
TuningEvaluationRecord tuningEvaluationRecord(const std::vector<dynamics::Maneuver>& maneuvers,
                                              const Evaluation& evaluation);

/// The tuning's record; `holdout` is empty, or the held-out maneuvers.
TuningFile tuningFile(const TuningResult& result, TuningAlgorithm algorithm,
                      const std::vector<dynamics::Maneuver>& training,
                      const std::vector<dynamics::Maneuver>& holdout);

void to_json(nlohmann::json& json, const TuningCaseRecord& record);
void from_json(const nlohmann::json& json, TuningCaseRecord& record);
void to_json(nlohmann::json& json, const TuningEvaluationRecord& record);
void from_json(const nlohmann::json& json, TuningEvaluationRecord& record);
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TuningSetRecord, untuned, tuned)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TuningParameterRecord, before, after)
void to_json(nlohmann::json& json, const TuningFile& file);
void from_json(const nlohmann::json& json, TuningFile& file);

}  // namespace steercal::calibration

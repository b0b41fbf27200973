#pragma once
// bench.json, written by `steercal bench` and read by the pipeline's report: the Fig. 4
// timing table, per model, and Simbody's Model 1 when it ran. One struct for the writer
// and the reader.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace steercal::cli {

struct BenchSchemesRecord {  // compute seconds per simulated second, per integration scheme
  double rk4_20ms = 0.0, euler_7ms = 0.0, rk4_1ms = 0.0;
};

struct BenchModelRecord {
  std::string model;
  double rhs_microseconds = 0.0;  // 0: not measured (the linear model)
  BenchSchemesRecord seconds_per_simulated_second;
};

struct BenchPeerRecord {
  double rhs_microseconds = 0.0, seconds_per_simulated_second = 0.0;
};

struct BenchFile {
  std::string machine;
  int repeats = 0;
  std::string maneuver;
  std::vector<BenchModelRecord> models;
  std::optional<BenchPeerRecord> simbody_model1;  // when Simbody ran on Model 1
};

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(BenchSchemesRecord, rk4_20ms, euler_7ms, rk4_1ms)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(BenchModelRecord, model, rhs_microseconds,
                                   seconds_per_simulated_second)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(BenchPeerRecord, rhs_microseconds, seconds_per_simulated_second)
void to_json(nlohmann::json& json, const BenchFile& file);
void from_json(const nlohmann::json& json, BenchFile& file);

}  // namespace steercal::cli

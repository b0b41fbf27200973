#include "steercal/bench_file.hpp"

#include "steercal/common/json_optional.hpp"

namespace steercal::cli {

void to_json(nlohmann::json& json, const BenchFile& file) {
  json = {{"machine", file.machine},
          {"repeats", file.repeats},
          {"maneuver", file.maneuver},
          {"models", file.models}};
  if (file.simbody_model1) json["simbody_model1"] = *file.simbody_model1;
}

void from_json(const nlohmann::json& json, BenchFile& file) {
  json.at("machine").get_to(file.machine);
  json.at("repeats").get_to(file.repeats);
  json.at("maneuver").get_to(file.maneuver);
  json.at("models").get_to(file.models);
  file.simbody_model1 = optionalMember<BenchPeerRecord>(json, "simbody_model1");
}

}  // namespace steercal::cli

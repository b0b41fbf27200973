#pragma once
// The bundled live start (data/maneuvers/drive-80kph.yaml) with another duration, for the
// real-time tests.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace steercal::realtime::testing {

inline const std::filesystem::path kSource = STEERCAL_SOURCE_DIR;
inline const std::filesystem::path kReference = kSource / "data/vehicles/reference.yaml";

/// The maneuver in `directory`/`name`.yaml, lasting `duration` s, steered as `input` says.
inline std::filesystem::path liveManeuver(const std::filesystem::path& directory, double duration,
                                          const std::string& name,
                                          const std::string& input = "steering_wheel") {
  std::ifstream in(kSource / "data/maneuvers/drive-80kph.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto replace = [&](const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
  };
  replace("duration: 60.0", "duration: " + std::to_string(duration));
  if (input == "steering_wheel_torque") {
    replace("input: steering_wheel", "input: steering_wheel_torque");
    replace("value_deg: 0.0", "value_nm: 0.0");
  }
  const auto path = directory / (name + ".yaml");
  std::ofstream(path) << text;
  return path;
}

}  // namespace steercal::realtime::testing

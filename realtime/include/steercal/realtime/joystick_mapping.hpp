#pragma once
// A steering wheel's or gamepad's mapping (YAML, schema steercal.joystick/1;
// docs/realtime.md, "Joystick mapping"): which axis steers, which are the pedals and which
// buttons shift, with their ranges and directions, and the force feedback's gain and limit.
// An axis reads -1 to 1 (SDL's -32768 to 32767).

#include <filesystem>
#include <optional>
#include <string>

#include "steercal/common/input_error.hpp"

namespace steercal::realtime {

struct SteeringAxis {
  int axis = 0;
  /// The input at full deflection each way: a steering-wheel angle, rad (angle mode), or a
  /// torque, N·m (torque mode).
  std::optional<double> full_scale_angle, full_scale_torque;
  bool invert = false;
};

/// A pedal: its axis reads `released` at rest and `pressed` fully down (either way round).
struct PedalAxis {
  int axis = 0;
  double released = -1.0, pressed = 1.0;
  /// 0–1 from the axis's reading, clamped.
  double travel(double reading) const;
};

struct ForceFeedback {
  double gain = 1.0;           // device level per N·m of the model's torque, over max_torque
  double max_torque_nm = 5.0;  // the torque at the device's full level; beyond it, clipped
};

struct JoystickMapping {
  std::string source;
  SteeringAxis steering;
  std::optional<PedalAxis> throttle, brake;
  std::optional<int> gear_up, gear_down;  // buttons: sequential shifting
  std::optional<ForceFeedback> force_feedback;
};

class JoystickMappingError : public InputFileError {
 public:
  JoystickMappingError(std::string file, std::vector<std::string> problems)
      : InputFileError("joystick mapping", std::move(file), std::move(problems)) {}
};

JoystickMapping parseJoystickMapping(const std::string& text, const std::string& source);
JoystickMapping loadJoystickMapping(const std::filesystem::path& path);

}  // namespace steercal::realtime

#include "steercal/realtime/joystick_mapping.hpp"

#include <algorithm>
#include <numbers>

#include "steercal/common/file_bytes.hpp"
#include "steercal/common/yaml_input.hpp"

namespace steercal::realtime {
namespace {

constexpr const char* kSchema = "steercal.joystick/1";
// SDL numbers a device's axes and buttons from 0; no device has hundreds.
constexpr double kMaxIndex = 255;

int readIndex(YamlMap& m, std::string_view key) {
  double index = 0.0;
  m.number(key, "", index);
  if (index < 0.0 || index > kMaxIndex || index != static_cast<int>(index)) {
    m.fail(key, "a whole number from 0 to 255 (SDL numbers a device's axes and buttons from 0)");
    return 0;
  }
  return static_cast<int>(index);
}

void readSteering(YamlMap& m, SteeringAxis& s) {
  s.axis = readIndex(m, "axis");
  // Which keys are written decides "exactly one"; a value that is no number is its own
  // problem, not also a missing key.
  if (m.has("full_scale_deg") == m.has("full_scale_nm"))
    m.fail("full_scale_deg",
           "exactly one of full_scale_deg (angle mode: the steering-wheel angle at full "
           "deflection) and full_scale_nm (torque mode)");
  std::optional<double> degrees, torque;
  m.number("full_scale_deg", "deg", degrees);
  m.number("full_scale_nm", "N·m", torque);
  if (!(degrees.value_or(1.0) > 0.0) || !(torque.value_or(1.0) > 0.0))
    m.fail(degrees ? "full_scale_deg" : "full_scale_nm", "a positive number");
  if (degrees) s.full_scale_angle = *degrees * std::numbers::pi / 180.0;
  s.full_scale_torque = torque;
  m.boolean("invert", s.invert);
}

void readPedal(YamlMap& m, PedalAxis& p) {
  p.axis = readIndex(m, "axis");
  std::optional<double> released, pressed;
  for (const auto& [key, value] : {std::pair{"released", &released}, {"pressed", &pressed}}) {
    if (!m.has(key)) m.fail(key, "an axis reading from -1 to 1 (required)");
    m.number(key, "", *value);
    if (*value && (**value < -1.0 || **value > 1.0)) {
      m.fail(key, "an axis reading from -1 to 1");
      value->reset();
    }
  }
  // Compared only when both are numbers, so that one bad value is one problem.
  if (released && pressed && *released == *pressed)
    m.fail("pressed", "a reading other than released's");
  p.released = released.value_or(p.released);
  p.pressed = pressed.value_or(p.pressed);
}

void readFeedback(YamlMap& m, ForceFeedback& f) {
  m.number("gain", "", f.gain);
  m.number("max_torque_nm", "N·m", f.max_torque_nm);
  if (!(f.gain >= 0.0 && f.gain <= 10.0)) m.fail("gain", "a number from 0 to 10");
  if (!(f.max_torque_nm > 0.0)) m.fail("max_torque_nm", "a positive number");
}

}  // namespace

double PedalAxis::travel(double reading) const {
  return std::clamp((reading - released) / (pressed - released), 0.0, 1.0);
}

JoystickMapping parseJoystickMapping(const std::string& text, const std::string& source) {
  InputProblems problems(source);
  YamlReader reader(problems);
  const auto root = reader.loadDocument(text);
  JoystickMapping mapping;
  mapping.source = source;
  if (root && !root->IsMap())
    reader.fail(root->Mark(), "document", describeYaml(*root),
                std::string("a map with schema: ") + kSchema);
  if (root && root->IsMap()) {
    YamlMap top(reader, *root, "", root->Mark());
    top.choice("schema", {kSchema});
    top.map("steering", [&](YamlMap& m) { readSteering(m, mapping.steering); });
    top.map(
        "throttle", [&](YamlMap& m) { readPedal(m, mapping.throttle.emplace()); }, Need::Optional);
    top.map(
        "brake", [&](YamlMap& m) { readPedal(m, mapping.brake.emplace()); }, Need::Optional);
    top.map(
        "gear_up", [&](YamlMap& m) { mapping.gear_up = readIndex(m, "button"); }, Need::Optional);
    top.map(
        "gear_down", [&](YamlMap& m) { mapping.gear_down = readIndex(m, "button"); },
        Need::Optional);
    top.map(
        "force_feedback", [&](YamlMap& m) { readFeedback(m, mapping.force_feedback.emplace()); },
        Need::Optional);
    if (mapping.gear_up.has_value() != mapping.gear_down.has_value())
      top.fail(mapping.gear_up ? "gear_up" : "gear_down",
               "both gear_up and gear_down, or neither (then the gearbox shifts itself)");
    top.rejectUnknownKeys();
  }
  problems.throwIfAny<JoystickMappingError>();
  return mapping;
}

JoystickMapping loadJoystickMapping(const std::filesystem::path& path) {
  try {
    return parseJoystickMapping(readFileBytes(path, kMaxTextInputBytes), path.string());
  } catch (const FileReadError& e) {
    throw JoystickMappingError(path.string(), {e.what()});
  }
}

}  // namespace steercal::realtime

// libFuzzer harness of the joystick mapping's reader (docs/realtime.md, "Joystick mapping";
// docs/reliability.md#fuzzing). A JoystickMappingError is its one way to refuse a file; a
// mapping it accepts must keep the rules the page states (std::abort otherwise), and a
// pedal's travel must stay within 0–1 for any reading.

#include "steercal/realtime/joystick_mapping.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

void checkPedal(const steercal::realtime::PedalAxis& p) {
  require(p.axis >= 0 && p.axis <= 255);
  require(p.released >= -1.0 && p.released <= 1.0 && p.pressed >= -1.0 && p.pressed <= 1.0);
  require(p.released != p.pressed);
  for (double reading : {-1.0, -0.3, 0.0, 0.7, 1.0}) {
    const double travel = p.travel(reading);
    require(travel >= 0.0 && travel <= 1.0);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace steercal::realtime;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const JoystickMapping m = parseJoystickMapping(text, "fuzz.yaml");
    const SteeringAxis& s = m.steering;
    require(s.axis >= 0 && s.axis <= 255);
    require(s.full_scale_angle.has_value() != s.full_scale_torque.has_value());
    const double scale = s.full_scale_angle ? *s.full_scale_angle : *s.full_scale_torque;
    require(std::isfinite(scale) && scale > 0.0);
    if (m.throttle) checkPedal(*m.throttle);
    if (m.brake) checkPedal(*m.brake);
    require(m.gear_up.has_value() == m.gear_down.has_value());
    if (m.force_feedback)
      require(m.force_feedback->gain >= 0.0 && m.force_feedback->gain <= 10.0 &&
              m.force_feedback->max_torque_nm > 0.0 &&
              std::isfinite(m.force_feedback->max_torque_nm));
  } catch (const JoystickMappingError&) {
  }
  return 0;
}

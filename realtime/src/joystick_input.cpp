#include "steercal/realtime/joystick_input.hpp"

#include <SDL2/SDL.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "steercal/realtime/fixed_rate_loop.hpp"

namespace steercal::realtime {
namespace sdl {

/// SDL's joystick subsystem, initialised for as long as the object lives (SDL counts them).
struct JoystickSubsystem {
  JoystickSubsystem() {
    // A simulator's window may have the focus, not this process's.
    SDL_SetHint(SDL_HINT_JOYSTICK_ALLOW_BACKGROUND_EVENTS, "1");
    if (SDL_InitSubSystem(SDL_INIT_JOYSTICK) != 0)
      throw std::runtime_error(std::string("SDL cannot open its joysticks: ") + SDL_GetError());
  }
  ~JoystickSubsystem() { SDL_QuitSubSystem(SDL_INIT_JOYSTICK); }
  JoystickSubsystem(const JoystickSubsystem&) = delete;
  JoystickSubsystem& operator=(const JoystickSubsystem&) = delete;
};

}  // namespace sdl

namespace {

// The device's force feedback at most this often: a USB wheel takes about 1 ms per update.
constexpr std::int64_t kFeedbackIntervalNs = 10'000'000;

double axisReading(SDL_Joystick* j, int axis) {
  return std::clamp(SDL_JoystickGetAxis(j, axis) / 32767.0, -1.0, 1.0);
}

}  // namespace

struct JoystickInput::Device {
  sdl::JoystickSubsystem subsystem;
  SDL_Joystick* joystick = nullptr;
  SDL_Haptic* haptic = nullptr;
  int effect = -1;
  SDL_HapticEffect constant{};
  ~Device() {
    if (haptic) SDL_HapticClose(haptic);
    if (haptic) SDL_QuitSubSystem(SDL_INIT_HAPTIC);
    if (joystick) SDL_JoystickClose(joystick);
  }
};

std::vector<std::string> listJoysticks() {
  sdl::JoystickSubsystem subsystem;
  std::vector<std::string> lines;
  for (int i = 0; i < SDL_NumJoysticks(); ++i) {
    SDL_Joystick* j = SDL_JoystickOpen(i);
    if (!j) {
      lines.push_back(fmt::format("{}: cannot open: {}", i, SDL_GetError()));
      continue;
    }
    const char* name = SDL_JoystickName(j);
    lines.push_back(fmt::format("{}: {}, {} axes, {} buttons{}", i, name ? name : "(unnamed)",
                                SDL_JoystickNumAxes(j), SDL_JoystickNumButtons(j),
                                SDL_JoystickIsHaptic(j) == 1 ? ", force feedback" : ""));
    SDL_JoystickClose(j);
  }
  return lines;
}

JoystickInput::JoystickInput(int index, JoystickMapping mapping, bool torque_steered,
                             int forward_gears)
    : device_(std::make_unique<Device>()),
      mapping_(std::move(mapping)),
      forward_gears_(forward_gears) {
  const std::string& file = mapping_.source;
  if (torque_steered != mapping_.steering.full_scale_torque.has_value())
    throw std::runtime_error(
        fmt::format("{}: steering: the run is steered by {}, so the mapping needs full_scale_{}",
                    file, torque_steered ? "torque" : "angle", torque_steered ? "nm" : "deg"));
  if (index < 0 || index >= SDL_NumJoysticks())
    throw std::runtime_error(fmt::format(
        "joystick {}: SDL sees {} device(s) (steercal drive --list-joysticks lists them)", index,
        SDL_NumJoysticks()));
  device_->joystick = SDL_JoystickOpen(index);
  if (!device_->joystick)
    throw std::runtime_error(fmt::format("joystick {}: cannot open: {}", index, SDL_GetError()));
  SDL_Joystick* j = device_->joystick;
  name_ = SDL_JoystickName(j) ? SDL_JoystickName(j) : "(unnamed)";
  const auto need = [&](const char* what, int wanted, int has, const char* kind) {
    if (wanted >= has)
      throw std::runtime_error(fmt::format("{}: {}: {} {} of '{}', which has {} {}s (0–{})", file,
                                           what, kind, wanted, name_, has, kind, has - 1));
  };
  const int axes = SDL_JoystickNumAxes(j), buttons = SDL_JoystickNumButtons(j);
  need("steering.axis", mapping_.steering.axis, axes, "axis");
  if (mapping_.throttle) need("throttle.axis", mapping_.throttle->axis, axes, "axis");
  if (mapping_.brake) need("brake.axis", mapping_.brake->axis, axes, "axis");
  if (mapping_.gear_up) need("gear_up.button", *mapping_.gear_up, buttons, "button");
  if (mapping_.gear_down) need("gear_down.button", *mapping_.gear_down, buttons, "button");
  if (!mapping_.force_feedback) return;
  if (SDL_JoystickIsHaptic(j) != 1) {
    feedback_note_ = fmt::format("'{}' has no force feedback", name_);
    return;
  }
  if (SDL_InitSubSystem(SDL_INIT_HAPTIC) != 0) {
    feedback_note_ = std::string("SDL cannot open its haptic devices: ") + SDL_GetError();
    return;
  }
  device_->haptic = SDL_HapticOpenFromJoystick(j);
  if (!device_->haptic || !(SDL_HapticQuery(device_->haptic) & SDL_HAPTIC_CONSTANT)) {
    feedback_note_ = fmt::format("'{}' has no constant-force effect", name_);
    return;
  }
  SDL_HapticEffect& e = device_->constant;
  e.type = SDL_HAPTIC_CONSTANT;
  e.constant.direction.type = SDL_HAPTIC_CARTESIAN;
  e.constant.direction.dir[0] = 1;  // along the wheel's axis: + turns it to the right
  e.constant.length = SDL_HAPTIC_INFINITY;
  device_->effect = SDL_HapticNewEffect(device_->haptic, &e);
  if (device_->effect < 0 || SDL_HapticRunEffect(device_->haptic, device_->effect, 1) != 0) {
    feedback_note_ = std::string("the constant-force effect does not start: ") + SDL_GetError();
    device_->effect = -1;
  }
}

JoystickInput::~JoystickInput() = default;

DriverControls JoystickInput::sample(double, std::int64_t, int engaged_gear) {
  SDL_JoystickUpdate();
  SDL_Joystick* j = device_->joystick;
  ++counts_.received;
  // A device unplugged reads 0 on every axis: half throttle on a pedal that rests at -1. The
  // inputs go to the safe state instead, the steering held, until the run ends.
  if (SDL_JoystickGetAttached(j) != SDL_TRUE) {
    if (!detached_) ++counts_.timeouts;
    detached_ = true;
    return safeStateFrom(last_);
  }
  ++counts_.accepted;
  DriverControls c;
  const SteeringAxis& s = mapping_.steering;
  const double deflection = (s.invert ? -1.0 : 1.0) * axisReading(j, s.axis);
  c.steering = deflection * (s.full_scale_angle ? *s.full_scale_angle : *s.full_scale_torque);
  if (mapping_.throttle)
    c.throttle = mapping_.throttle->travel(axisReading(j, mapping_.throttle->axis));
  if (mapping_.brake) c.brake = mapping_.brake->travel(axisReading(j, mapping_.brake->axis));
  if (mapping_.gear_up) {
    // Sequential: a press shifts one gear from the engaged one, and the box is manual from
    // then on.
    const bool up = SDL_JoystickGetButton(j, *mapping_.gear_up) == 1,
               down = SDL_JoystickGetButton(j, *mapping_.gear_down) == 1;
    const int from = manual_gear_ == kGearAutomatic ? engaged_gear : manual_gear_;
    if (up && !up_was_down_) manual_gear_ = std::min(from + 1, forward_gears_);
    if (down && !down_was_down_) manual_gear_ = std::max(from - 1, -1);
    up_was_down_ = up;
    down_was_down_ = down;
  }
  c.gear = manual_gear_;
  last_ = c;
  return c;
}

void JoystickInput::feedback(double torque_nm) {
  if (device_->effect < 0 || detached_) return;
  const std::int64_t now = monotonicNow();
  if (now - last_feedback_ns_ < kFeedbackIntervalNs) return;
  last_feedback_ns_ = now;
  const ForceFeedback& f = *mapping_.force_feedback;
  const double level = std::clamp(f.gain * torque_nm / f.max_torque_nm, -1.0, 1.0);
  device_->constant.constant.level = static_cast<Sint16>(std::lround(level * 32767.0));
  SDL_HapticUpdateEffect(device_->haptic, device_->effect, &device_->constant);
}

std::string JoystickInput::status() const {
  return fmt::format("joystick '{}'{}{}", name_,
                     manual_gear_ == kGearAutomatic ? "" : fmt::format(", gear {}", manual_gear_),
                     detached_ ? ", DISCONNECTED: safe state" : "");
}

}  // namespace steercal::realtime

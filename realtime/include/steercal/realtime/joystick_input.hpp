#pragma once
// The driver's inputs from a steering wheel or gamepad through SDL2 (`drive --input
// joystick[:INDEX]`; docs/realtime.md, "Joystick"), mapped by a JoystickMapping. When the
// mapping asks for force feedback and the device has SDL's constant-force effect, the device
// plays the model's steering feedback torque. SDL is kept behind this header.

#include <memory>
#include <string>
#include <vector>

#include "steercal/realtime/input_source.hpp"
#include "steercal/realtime/joystick_mapping.hpp"

namespace steercal::realtime {

/// The devices SDL sees: index, name, axes, buttons, and whether each has force feedback.
std::vector<std::string> listJoysticks();

class JoystickInput final : public InputSource {
 public:
  /// Opens device `index`; throws std::runtime_error with SDL's reason, or when the mapping
  /// names an axis or button the device does not have, or steers in the other mode.
  JoystickInput(int index, JoystickMapping mapping, bool torque_steered, int forward_gears);
  ~JoystickInput() override;
  DriverControls sample(double t, std::int64_t now_ns, int engaged_gear) override;
  /// After the device was unplugged: the safe state, for the rest of the run.
  bool safeState() const override { return detached_; }
  std::string status() const override;
  InputCounters counters() const override { return counts_; }
  void feedback(double torque_nm) override;
  /// Why the device plays no force feedback, if it does not; empty when it does.
  const std::string& feedbackNote() const { return feedback_note_; }

 private:
  struct Device;
  std::unique_ptr<Device> device_;
  JoystickMapping mapping_;
  std::string name_;
  int forward_gears_;
  int manual_gear_ = kGearAutomatic;
  bool up_was_down_ = false, down_was_down_ = false;
  bool detached_ = false;
  DriverControls last_;
  InputCounters counts_;
  std::string feedback_note_;
  std::int64_t last_feedback_ns_ = 0;
};

}  // namespace steercal::realtime

#pragma once
// Where a live run's driver inputs come from (docs/realtime.md, "Inputs"): UDP packets, a
// steering wheel or gamepad, or a recorded table. The loop samples its source once at the
// start of every step.

#include <cstdint>
#include <string>

#include "steercal/realtime/live_vehicle.hpp"

namespace steercal::realtime {

/// What a source with a timeout applies when its inputs stop: throttle released, this much
/// brake, the steering held where it was and the gear kept.
inline constexpr double kSafeStateBrake = 0.3;

/// The safe state from the last inputs taken.
inline DriverControls safeStateFrom(const DriverControls& last) {
  return {last.steering, 0.0, kSafeStateBrake, last.gear};
}

/// A source's counts, for the run's summary.
struct InputCounters {
  long received = 0;   // datagrams or events read
  long accepted = 0;   // taken as the latest input
  long dropped = 0;    // duplicates and packets out of order
  long malformed = 0;  // refused: size, magic, version, a value
  long timeouts = 0;   // times the inputs went to the safe state after having been live
};

class InputSource {
 public:
  virtual ~InputSource() = default;
  /// The inputs for a step that starts at simulated time `t`, at `now_ns` on the monotonic
  /// clock, with the car in `engaged_gear`.
  virtual DriverControls sample(double t, std::int64_t now_ns, int engaged_gear) = 0;
  /// Whether the last sample was the safe state (no input within the timeout).
  virtual bool safeState() const { return false; }
  /// A few words for the status line: what the source has had.
  virtual std::string status() const = 0;
  virtual InputCounters counters() const { return {}; }
  /// Why the last malformed input was refused; empty when none was.
  virtual std::string lastProblem() const { return {}; }
  /// The steering feedback torque for a force-feedback device, N·m, once a step.
  virtual void feedback(double /*torque_nm*/) {}
};

}  // namespace steercal::realtime

#pragma once
// Recorded driver inputs (docs/maneuver-file.md, "Recorded inputs"): a CSV of time-stamped
// samples that `simulate --inputs` plays in place of a maneuver's own inputs, and that
// `simulate --record-inputs` writes, one row per step at full precision, so that a run's
// own record replays it bit for bit.
//
// Columns, by name, in any order (others are ignored, so a run's output CSV is accepted):
//   t_s                         s, strictly increasing; required
//   rack_m | steering_wheel_angle_rad | steering_wheel_torque_nm
//                               the steering, the one the maneuver's steering.input names;
//                               required
//   throttle, brake             fractions 0–1; optional
//   gear                        1 first, 0 neutral, -1 reverse; optional
// The steering and pedals are joined by straight lines between samples and held beyond
// them; a gear holds from its sample to the next.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "steercal/dynamics/vehicle/maneuver.hpp"

namespace steercal::dynamics {

struct DriverInputs {
  SteeringInput steering_input = SteeringInput::Rack;
  std::vector<double> times, steering;
  std::optional<std::vector<double>> throttle, brake;
  std::optional<std::vector<double>> gear;
};

class DriverInputsError : public InputFileError {
 public:
  DriverInputsError(std::string file, std::vector<std::string> problems)
      : InputFileError("driver inputs", std::move(file), std::move(problems)) {}
};

/// The CSV column of a steering input.
const char* steeringColumn(SteeringInput input);

/// Reads and checks the samples for a maneuver steered by `input`; every problem is reported
/// at once, each naming file:line, the column, the value and the rule.
DriverInputs parseDriverInputs(const std::string& text, const std::string& source,
                               SteeringInput input);
DriverInputs loadDriverInputs(const std::filesystem::path& path, SteeringInput input);

/// The maneuver with its steering taken from the samples, and each pedal's when the maneuver
/// has the pedal or its column ever presses it (with the throttle, the gear too).
Maneuver withDriverInputs(Maneuver maneuver, const DriverInputs& inputs);

/// One step's applied driver inputs, at its start: what a record holds and a replay plays.
struct AppliedInputs {
  double t = 0.0;
  double steering = 0.0;  // in the steering input's SI unit
  double throttle = 0.0, brake = 0.0;
  int gear = 0;
};

/// The columns a record of a maneuver's run holds: the steering, and the pedals and gear
/// only when the maneuver uses them (a replay would otherwise drive a car that coasted).
struct RecordedColumns {
  SteeringInput steering = SteeringInput::Rack;
  bool throttle = false, brake = false;
};
RecordedColumns recordedColumns(const Maneuver& maneuver);

/// The record of a run's inputs: the header, and one row per applied sample, each number
/// at 17 significant digits, so that the doubles read back are the ones written.
std::string driverInputsHeader(const RecordedColumns& columns);
std::string driverInputsRow(const RecordedColumns& columns, const AppliedInputs& applied);

}  // namespace steercal::dynamics

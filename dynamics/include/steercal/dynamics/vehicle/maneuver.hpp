#pragma once
// Maneuver files (YAML, schema steercal.maneuver/1; docs/maneuver-file.md): the steering
// input, the initial speed, speed hold and the duration (docs/reference-car.md, paper Fig. 2–3).
//
// The steering input is an angle or a torque (docs/vehicle-models.md, "Steering system"). In
// angle mode it is the rack's driving constraint r = r(t) (paper §2): a steering-wheel angle
// θ_sw(t) becomes r = c·θ_sw with the vehicle's rack–pinion gain c. In torque mode the
// driver's torque on the steering wheel is applied, and the rack moves as the dynamics
// make it. Rack displacement is positive to the left (+y).

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "steercal/common/cubic_spline.hpp"
#include "steercal/common/enum_names.hpp"
#include "steercal/common/input_error.hpp"

namespace steercal::dynamics {

enum class SteeringInput { Rack, SteeringWheel, SteeringWheelTorque };
enum class SteeringShape { RampStep, Sine, Table, Linear };

inline constexpr EnumNames<SteeringInput, 3> kSteeringInputNames{
    {{"rack", SteeringInput::Rack},
     {"steering_wheel", SteeringInput::SteeringWheel},
     {"steering_wheel_torque", SteeringInput::SteeringWheelTorque}}};
inline constexpr EnumNames<SteeringShape, 3> kPedalShapeNames{
    {{"ramp_step", SteeringShape::RampStep},
     {"table", SteeringShape::Table},
     {"linear", SteeringShape::Linear}}};
inline constexpr EnumNames<SteeringShape, 4> kSteeringShapeNames{
    {{"ramp_step", SteeringShape::RampStep},
     {"sine", SteeringShape::Sine},
     {"table", SteeringShape::Table},
     {"linear", SteeringShape::Linear}}};

/// The gear selector (docs/maneuver-file.md): drive (the automatic shift schedule), neutral,
/// reverse, or manual (the maneuver's gear numbers).
enum class GearSelector { Drive, Neutral, Reverse, Manual };
inline constexpr EnumNames<GearSelector, 4> kGearSelectorNames{{{"drive", GearSelector::Drive},
                                                                {"neutral", GearSelector::Neutral},
                                                                {"reverse", GearSelector::Reverse},
                                                                {"manual", GearSelector::Manual}}};

/// One driver input over time: the steering's, or a pedal's.
struct InputProfile {
  SteeringInput input = SteeringInput::Rack;  // the steering's; unused for a pedal
  SteeringShape shape = SteeringShape::RampStep;
  // In the input's unit: m for the rack, rad for the steering wheel, N·m for its torque, a
  // fraction for the brake.
  double start = 0.0;        // s: ramp start, or sine start
  double end = 0.0;          // s: ramp end
  double value = 0.0;        // ramp: the held value
  double amplitude = 0.0;    // sine
  double frequency = 0.0;    // sine, Hz
  double cycles = 0.0;       // sine; 0 runs to the end of the maneuver
  NaturalCubicSpline table;  // table: value over time, held constant beyond its ends
  // table and linear: the points; linear joins them by straight lines (recorded samples)
  std::vector<double> table_times, table_values;

  /// The input and its first two time derivatives at t.
  void evaluate(double t, double& value, double& rate, double& acceleration) const;
};

/// The closed-loop driver (docs/maneuver-file.md, "driver"; docs/vehicle-models.md, "The
/// closed-loop driver"): it steers the car along a path by preview, and with a target speed
/// works the throttle and the brake.
struct DriverSpec {
  /// The path's points in the ground frame, m, in driving order; empty: the course's
  /// centreline.
  std::vector<double> path_x, path_y;
  /// The target speed, m/s, against time, s, joined by straight lines and held beyond its
  /// ends; one entry is a constant; empty: the driver steers only.
  std::vector<double> speed_times, target_speeds;
  double preview_time = 0.4;        // s: how far ahead the driver looks, as time at speed
  double steering_lead = 0.4;       // s: how far the driver leads the steering target
  double steering_bandwidth = 4.0;  // Hz: the arms' second-order lag on the steering wheel
  bool controlsSpeed() const { return !target_speeds.empty(); }
  /// The target speed at t, m/s.
  double targetSpeedAt(double t) const;
};

/// One section of a course's lanes: from x = start to x = end (ground frame, m), between
/// the boundaries y = right and y = left.
struct LaneSection {
  std::string name;
  double start = 0.0, end = 0.0;
  double right = 0.0, left = 0.0;
};

/// A course of lanes the car must stay inside (docs/maneuver-file.md, "course"): the
/// ISO 3888-1 double lane change, sized from the vehicle's width, or lanes given in the file.
struct CourseSpec {
  std::optional<double> iso_3888_1_entry;  // x of the first cones, m
  std::vector<LaneSection> lanes;
};

struct Maneuver {
  std::string name;
  std::string source;          // the file it came from
  double initial_speed = 0.0;  // m/s
  double duration = 0.0;       // s
  bool speed_hold = false;     // PI drive holding the initial speed
  InputProfile steering;
  /// Torque mode: the steering is given as the driver's torque on the steering wheel.
  bool torqueSteered() const { return steering.input == SteeringInput::SteeringWheelTorque; }
  /// The driver's torque on the steering wheel at t, N·m (torque mode).
  double steeringWheelTorque(double t) const;
  /// The brake input b ∈ [0, 1] (1: each wheel's full brake torque); none: never braked.
  std::optional<InputProfile> brake;
  /// The throttle input ∈ [0, 1] (1: the engine's full-load torque); none: the engine is
  /// not driven, and the car coasts or holds its speed as speed_hold says.
  std::optional<InputProfile> throttle;
  GearSelector gear = GearSelector::Drive;
  /// Manual: from each time on, the gear of the same index (1 first; 0 neutral; -1 reverse).
  std::vector<double> manual_gear_times;
  std::vector<int> manual_gears;
  /// b at t: the profile clamped to [0, 1] (a table's spline may overshoot between points).
  double brakeAt(double t) const;
  /// The throttle at t, clamped to [0, 1].
  double throttleAt(double t) const;
  /// Manual: the gear selected at t (the first one before the first time).
  int manualGearAt(double t) const;
  /// The closed-loop driver, which then steers (in angle mode, by the steering wheel) in
  /// place of `steering`, and with a target speed presses the pedals.
  std::optional<DriverSpec> driver;
  std::optional<CourseSpec> course;
  /// Live inputs (docs/realtime.md): the steering, the pedals the maneuver has and the gear
  /// come, step by step, from the caller of the run (VehicleRun::setLiveControls), in place
  /// of the profiles; the maneuver gives the start, the steering input and the pedals.
  bool live = false;
  bool driverSteers() const { return driver.has_value(); }
  bool driverPedals() const { return driver && driver->controlsSpeed(); }
  /// Whether the run has a throttle (the maneuver's or the driver's) and a brake.
  bool usesThrottle() const { return throttle.has_value() || driverPedals(); }
  bool usesBrake() const { return brake.has_value() || driverPedals(); }
};

class ManeuverFileError : public InputFileError {
 public:
  ManeuverFileError(std::string file, std::vector<std::string> problems)
      : InputFileError("maneuver", std::move(file), std::move(problems)) {}
};

/// Reads and checks a maneuver; every problem of the file is reported at once, each naming
/// file:line:col, the field, the value and what was expected.
Maneuver loadManeuverFile(const std::filesystem::path& path);
Maneuver parseManeuverText(const std::string& text, const std::string& source_name);

/// The rack motion of a maneuver for a vehicle with rack–pinion gain `gain` (m/rad), in
/// angle mode.
void rackMotion(const Maneuver& maneuver, double gain, double t, double& r, double& rdot,
                double& rddot);
/// A steering input's value and derivatives as the rack's: a steering-wheel angle times the
/// gain, a rack displacement as it is.
void steeringToRack(SteeringInput input, double gain, double& r, double& rdot, double& rddot);

/// The largest |r| the maneuver asks of the rack (m), with the file key that sets it; zero in
/// torque mode, where the rack is free.
struct LargestRack {
  double rack = 0.0;
  std::string key;  // "steering.value", "steering.amplitude_deg", ...
};
LargestRack largestRack(const Maneuver& maneuver, double gain);

}  // namespace steercal::dynamics

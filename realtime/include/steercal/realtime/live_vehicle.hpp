#pragma once
// steercal's library API for a simulator (docs/realtime.md, "The library API"): a vehicle
// model that a simulator steps at a fixed rate with its driver's inputs, and that hands back
// the state its visuals, motion platform and steering wheel need. The vehicle file, the
// model and, for Models 4 and 4k, the coefficient set are read once, at construction; then
// step() advances exactly one fixed step and allocates nothing, and the same inputs give the
// same bits.
//
// This header is the installed package's (find_package(steercal), steercal::steercal) and
// needs nothing but the standard library. Frames and signs are ISO 8855 (x forward, y left,
// z up; docs/conventions.md); units are SI unless a name says otherwise.

#include <array>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(STEERCAL_SHARED_LIBRARY)
#define STEERCAL_API __attribute__((visibility("default")))
#else
#define STEERCAL_API
#endif

namespace steercal::realtime {

/// DriverControls::gear for the automatic shift schedule.
inline constexpr int kGearAutomatic = 127;

/// The driver's inputs to one step, sampled at its start.
struct DriverControls {
  /// Angle mode: the steering-wheel angle, rad, positive as a positive rack; torque mode:
  /// the driver's torque on the steering wheel, N·m. Which one the maneuver's steering.input
  /// says (LiveVehicle::torqueSteered()). It is joined to the samples before it by straight
  /// lines and reaches the car two steps later (docs/realtime.md, "Timing").
  double steering = 0.0;
  double throttle = 0.0;  // 0 released – 1 full load; held over the step
  double brake = 0.0;     // 0 released – 1 each wheel's full brake torque; held over the step
  /// 1…n a forward gear, 0 neutral, -1 reverse, or kGearAutomatic; not used without a
  /// powertrain (a maneuver without a throttle).
  int gear = kGearAutomatic;
};

/// The inputs a step applied, from its start, after the limits (the record's input columns).
struct AppliedControls {
  double time_s = 0.0;
  double steering = 0.0;  // the steering input at time_s
  double throttle = 0.0, brake = 0.0;
  int gear = 0;  // engaged
};

struct WheelOutputs {
  std::array<double, 3> centre_m{};  // the wheel centre, ground frame
  double steer_rad = 0.0;            // the road wheel's steer to the chassis, + to the left
  double spin_rad = 0.0;             // the spin angle about the axle, + rolling forward
  double spin_rate_radps = 0.0;
  // The tyre's forces on the wheel, in its road frame: x along the wheel's heading in the
  // road plane, z the road's normal (docs/forces.md).
  double fx_n = 0.0, fy_n = 0.0, fz_n = 0.0;
};

/// The state after a step: a plain struct, copied out whole.
struct VehicleOutputs {
  double time_s = 0.0;
  /// The chassis frame's origin (between the front wheel centres at design), ground frame.
  std::array<double, 3> position_m{};
  /// The chassis's orientation, R = Rz(yaw)·Ry(pitch)·Rx(roll).
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  /// The chassis origin's velocity and the chassis's angular velocity, chassis axes.
  std::array<double, 3> velocity_mps{};
  std::array<double, 3> angular_rate_radps{};
  /// At the cueing point (LiveVehicleOptions), chassis axes: the acceleration, and the
  /// specific force (acceleration minus gravity: what an accelerometer there reads, +z
  /// 9.81 m/s² at rest), which a motion platform's washout filter takes.
  std::array<double, 3> cueing_acceleration_mps2{};
  std::array<double, 3> cueing_specific_force_mps2{};
  std::array<WheelOutputs, 4> wheels{};  // front left, front right, rear left, rear right
  double speed_mps = 0.0;                // of the chassis's centre of mass
  double rack_m = 0.0;
  double steering_wheel_angle_rad = 0.0;
  /// The torque the steering system puts on the driver's hands, N·m, the one a force-feedback
  /// wheel plays: angle mode, the torque needed to hold the wheel on its path (the drive's);
  /// torque mode, the torsion bar's.
  double steering_feedback_torque_nm = 0.0;
  double engine_speed_rpm = 0.0;  // 0 without a powertrain
  int gear = 0;                   // engaged: 1… forward, 0 neutral, -1 reverse
};

struct LiveVehicleOptions {
  std::string model = "1";             // 1, 2, 3, 4 or 4k (docs/vehicle-models.md)
  std::filesystem::path coefficients;  // Models 4 and 4k: the set's prefix
  double step_s = 1e-3;                // the fixed step (RK4)
  /// The cueing point, chassis frame, m: a motion platform's centre or the driver's head.
  std::array<double, 3> cueing_point_m{};
};

/// Any error of construction or of a step: the file, field, value and rule, or the time and
/// state at which a step failed. After a failed step the vehicle must not be stepped again.
class STEERCAL_API LiveVehicleError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

class STEERCAL_API LiveVehicle {
 public:
  /// Reads and checks the vehicle file and the maneuver, which gives the start (its initial
  /// speed, in its static equilibrium), the steering input, the pedals and the gear selector;
  /// its steering and pedal profiles are replaced by the inputs. Tyres in slip mode.
  LiveVehicle(const std::filesystem::path& vehicle_file, const std::filesystem::path& maneuver_file,
              const LiveVehicleOptions& options);
  ~LiveVehicle();
  LiveVehicle(LiveVehicle&&) noexcept;
  LiveVehicle& operator=(LiveVehicle&&) noexcept;

  /// One fixed step with the inputs. Non-finite values are refused (LiveVehicleError, the
  /// state unchanged); the steering is limited to the rack's travel (angle mode), the pedals
  /// to 0–1 and the gear to the gearbox's, and applied() says what was applied.
  const VehicleOutputs& step(const DriverControls& controls);
  /// The state now: after construction, the start.
  const VehicleOutputs& outputs() const;
  /// The inputs the last step applied, from its start (before any step: those at the start).
  AppliedControls applied() const;
  /// The inputs at the current time: the steering the last step reached, its pedals and gear.
  AppliedControls appliedNow() const;
  /// The last sample taken, at the end of the step after the current time, with the current
  /// pedals and gear: a record's last row, which the replay of the last step needs.
  AppliedControls appliedAhead() const;

  /// Models 4 and 4k: the steps that ended with a front wheel outside its coefficient
  /// set's validity range (the functions extrapolate there), and where the first one was;
  /// 0 and empty for the others.
  long rangeViolations() const;
  std::string firstRangeViolation() const;

  double stepSize() const;
  bool torqueSteered() const;
  /// Angle mode: the largest steering-wheel angle, rad, each way (the rack's travel).
  double steeringLimit() const;
  bool hasThrottle() const;
  bool hasBrake() const;
  int forwardGears() const;

  /// The output channels of `steercal simulate` at the current state, in its CSV order.
  static std::vector<std::string> channelNames();
  /// Fills `values` (channelNames().size() of them), allocating nothing.
  void channels(double* values) const;
  /// The column a record's steering input takes: rack_m, steering_wheel_angle_rad or
  /// steering_wheel_torque_nm.
  std::string steeringColumn() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace steercal::realtime

#pragma once
// The four multibody vehicle models of docs/vehicle-models.md (paper §3, Table 1), built from a
// vehicle file on the shared core (dynamics/mbs) by the subsystem builders of
// dynamics/src/vehicle/subsystems, following each model's recipe in model_registry.hpp.
//
// Frames: the ground frame is ISO 8855 (x forward, y left, z up) with the road at z = 0.
// The chassis body frame is the chassis frame of the vehicle file (origin at the midpoint
// of the front wheel centres at design ride height); its free joint to the ground has
// x, y, z, φ, θ, ψ with R = Rz(ψ)·Ry(θ)·Rx(φ). Every other body frame coincides with the
// chassis frame at design, except Model 4's front wheels and Model 4k's front wheels and
// wheel carriers, whose frame is the steered and cambered wheel frame. Arm angles follow the
// kinematics (LCA_B → LCA_F, right-hand rule, 0 at design) on both sides, so bump is a positive
// left and a negative right LCA angle.
//
// | model | bodies | coordinates | loop equations | DOF |
// |   1   |   14   |     28      |      13        | 15  |
// |   2   |   12   |     26      |      11        | 15  |
// |   3   |   12   |     26      |      11        | 15 (4 spins decoupled) |
// |   4   |    9   |     19      |       4        | 15  |
// |   4k  |   11   |     19      |       4        | 15  |
// The rack's driving constraint r = r(t) comes on top of the loop equations. The registry
// holds these counts, and the builder checks every model it builds against them.
//
// In torque mode (docs/vehicle-models.md, "Steering system") the rack is free: no driving
// constraint, and two more bodies' worth of freedom: a steering wheel on the chassis, on a
// torsion bar down to the pinion, and the rack. Every model then has a pinion geared to the
// rack (Models 4 and 4k gain it, with its gear equation), so the pinion's share of the
// column's inertia is in each; the rack and the steering wheel are independent coordinates.

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "steercal/dynamics/mbs/model.hpp"
#include "steercal/dynamics/vehicle/model_registry.hpp"
#include "steercal/dynamics/vehicle/vehicle_coordinates.hpp"
#include "steercal/fit/steering_function.hpp"
#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::dynamics {

/// The fitted functions of one front wheel (docs/vehicle-models.md, docs/fit.md): for Model 4
/// its steer and camber; for Model 4k also the wheel centre's path, both in the chassis frame
/// as functions of (z, r).
struct WheelSteeringFunctions {
  fit::SteeringFunction delta, gamma;
  fit::Frame frame = fit::Frame::Road;
  /// Model 4k: the wheel centre's x, y and z in the chassis frame, m.
  std::optional<std::array<fit::SteeringFunction, 3>> wheel_centre;
  /// A tuned front anti-roll bar, N·m/rad on the LCA angle difference, in place of the
  /// vehicle file's for the model that reads this set (docs/calibration.md).
  std::optional<double> front_anti_roll_bar_stiffness;
};

/// The prescribed rack displacement r(t) with its first two derivatives, given the
/// evaluation's inputs u (the closed-loop driver's command, VehicleInput).
using RackMotion =
    std::function<void(double t, ValueView u, double& r, double& rdot, double& rddot)>;
/// The driver's torque on the steering wheel at time t, N·m (torque mode), given the
/// evaluation's inputs u (a live driver's samples, VehicleInput).
using WheelTorque = std::function<double(double t, ValueView u)>;

/// How the steering is driven: the rack's motion prescribed (angle mode, the paper's), or the
/// driver's torque on the steering wheel, the rack free (torque mode).
enum class SteeringMode { Angle, Torque };

enum class WheelPosition { FrontLeft, FrontRight, RearLeft, RearRight };
inline constexpr std::array<WheelPosition, 4> kWheelPositions = {
    WheelPosition::FrontLeft, WheelPosition::FrontRight, WheelPosition::RearLeft,
    WheelPosition::RearRight};
const char* wheelPositionName(WheelPosition position);  // "fl", "fr", "rl", "rr"
/// The spin coordinate of one wheel.
constexpr VehicleCoordinate wheelSpin(WheelPosition position) {
  return static_cast<VehicleCoordinate>(static_cast<int>(VehicleCoordinate::SpinFrontLeft) +
                                        static_cast<int>(position));
}

struct WheelIndices {
  int body = 0;  // the spinning wheel
  int spin_coordinate = 0;
  Vec3 spin_axis_in_body;  // unit, body frame
  bool front = true;
  Side side = Side::Left;
};

/// Where the springs, dampers and bar attach, for the force elements.
struct SuspensionAttachments {
  std::array<BodyPoint, 2> front_spring_top, front_spring_bottom;  // by side
  std::array<BodyPoint, 2> rear_spring_top, rear_spring_bottom;
  std::array<BodyPoint, 2> rear_damper_top, rear_damper_bottom;
  /// Where each wheel's travel is measured, as the travel channels measure it (the stops
  /// act there): LCA_U on the LCA at the front, the wheel centre at the rear. By WheelPosition.
  std::array<BodyPoint, 4> travel_point;
};

/// The layout of a vehicle model's exogenous inputs u (evaluation_inputs.hpp), which every
/// evaluation is given: the forward speed, m/s, that Model 4's eq. 19 correction C_r(V) is
/// evaluated at; the brake and throttle inputs ∈ [0, 1], the maneuver's; and the engaged
/// gear (1 first, 0 neutral, -1 reverse), the selector's or the shift schedule's; and the
/// closed-loop driver's rack segment since its last sample (path_driver.hpp: RackSegment),
/// which a driven run's rack follows; and a live run's steering (live_steering.hpp): the
/// samples at the step's start, its end and the step after, in the steering input's unit,
/// joined by straight lines. The simulation holds them over each step; the static setup
/// uses none (an empty u).
enum VehicleInput {
  kSteeringSpeed = 0,
  kBrakeInput,
  kThrottleInput,
  kGearInput,
  kDriverRackTime,          // s, the segment's start
  kDriverRack,              // m
  kDriverRackRate,          // m/s
  kDriverRackAcceleration,  // m/s²
  kLiveSteeringTime0,       // s, the step's start
  kLiveSteering0,
  kLiveSteeringTime1,  // s, its end
  kLiveSteering1,
  kLiveSteeringTime2,  // s, the next step's end
  kLiveSteering2,
  kVehicleInputCount
};

struct VehicleModel {
  VehicleModelKind kind = VehicleModelKind::Model1;
  SteeringMode steering_mode = SteeringMode::Angle;
  /// Its last constraint is the rack's driving constraint in angle mode, the rack–pinion
  /// gear in torque mode: either way, the one through which the steering drives the rack.
  Model model;
  int loop_equations = 0;         // Table 1's count: constraint equations without the driver
  CoordinateHandles coordinates;  // where each named coordinate is in q
  std::vector<int> independent;   // 14: chassis 6, LCA angles 2, axle z and roll, 4 spins;
                                  // torque mode: then the rack and the steering wheel
  std::vector<int> decoupled;     // Models 3 and 4: the spin coordinates
  int chassis = 0, rack = 0, rear_axle = 0;
  double rack_pinion_gain = 0.0;      // m of rack per rad of pinion and steering wheel
  double pinion_polar_inertia = 0.0;  // kg·m², the column's, in angle mode a body in 1–3
  /// Torque mode: the column's torsion bar, friction and assist, and the driver's torque.
  std::optional<SteeringColumnSpec> column;
  WheelTorque wheel_torque;
  std::array<int, 2> lca{};              // by side
  std::array<WheelIndices, 4> wheels{};  // by WheelPosition
  SuspensionAttachments attachments;
  /// Model 4: the wheel's (z, r, φ) for the validity check.
  std::array<std::shared_ptr<const WheelSteeringFunctions>, 2> steering;  // by side, Model 4
  std::array<double, 2> lca_height_amplitude{}, lca_height_phase{}, lca_height_offset{};
  /// The index of a named coordinate in q.
  int coordinate(VehicleCoordinate name) const { return coordinates[name]; }
  /// Its position among the independent coordinates; throws std::logic_error when the
  /// coordinate is not independent.
  Eigen::Index independentIndex(VehicleCoordinate name) const;
  /// LCA_U's height change z(θ) of one side, as the kinematics defines it.
  double wheelHeight(Side side, double lca_angle) const;
  /// Where a body point is, chassis frame, with every coordinate zero (chassis at the
  /// ground origin, suspension at design). Not for Model 4's wheel frames, which are turned.
  Vec3 designPosition(const BodyPoint& point) const;
};

/// Builds a model from its registry recipe and checks it against its Table 1 counts. A model
/// that needs coefficient files (Model 4) needs both front wheels' functions (left, right);
/// the others ignore them. Throws std::invalid_argument when they are missing.
VehicleModel buildVehicleModel(
    const VehicleSpec& spec, VehicleModelKind kind, RackMotion rack,
    const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering = {});
/// The same in torque mode, steered by the driver's torque on the steering wheel. Throws
/// std::invalid_argument when the vehicle file has no steering.column or
/// steering.rack_end_stop.
VehicleModel buildTorqueSteeredVehicleModel(
    const VehicleSpec& spec, VehicleModelKind kind, WheelTorque torque,
    const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering = {});

/// Mass, CG and inertia about the CG of rigidly joined parts, chassis frame.
RigidBodySpec combineBodies(const std::vector<RigidBodySpec>& parts);
/// The whole vehicle as one rigid body at design, chassis frame: every body of its model.
RigidBodySpec wholeVehicle(const VehicleModel& vehicle);
/// An axisymmetric wheel's inertia tensor about its centre, for a unit spin axis.
Mat3 wheelInertia(const WheelInertiaSpec& wheel, const Vec3& spin_axis);

}  // namespace steercal::dynamics

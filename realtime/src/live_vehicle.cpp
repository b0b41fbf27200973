#include "steercal/realtime/live_vehicle.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>

#include "steercal/dynamics/vehicle/channels.hpp"
#include "steercal/dynamics/vehicle/driver_inputs.hpp"
#include "steercal/dynamics/vehicle/model_registry.hpp"
#include "steercal/dynamics/vehicle/simulation.hpp"
#include "steercal/dynamics/vehicle/steering_files.hpp"
#include "steercal/kinematics/vehicle_file.hpp"

namespace steercal::realtime {

using namespace steercal::dynamics;

namespace {

/// The maneuver as a live run's start: its profiles give way to the inputs.
Maneuver liveManeuver(const std::filesystem::path& file) {
  Maneuver maneuver = loadManeuverFile(file);
  if (maneuver.driver)
    throw LiveVehicleError(file.string() +
                           ": driver: a live run is steered and driven by its inputs; the "
                           "closed-loop driver's maneuver is for simulate");
  if (maneuver.speed_hold)
    throw LiveVehicleError(file.string() +
                           ": speed_hold: true: a live run's throttle and brake are the "
                           "driver's; give the maneuver throttle and brake profiles instead");
  maneuver.live = true;
  return maneuver;
}

std::array<std::shared_ptr<const WheelSteeringFunctions>, 2> steeringFunctions(
    const VehicleModelEntry& entry, const LiveVehicleOptions& options) {
  if (!entry.needs_coefficients) return {};
  if (options.coefficients.empty())
    throw LiveVehicleError(
        fmt::format("model {} needs its coefficient set: the prefix P of "
                    "P_{{delta,gamma{}}}_{{left,right}}.json",
                    entry.name, entry.needs_wheel_path ? ",wc_x,wc_y,wc_z" : ""));
  return loadSteeringFiles(options.coefficients, entry.needs_wheel_path);
}

SimulationOptions simulationOptionsFor(const LiveVehicleOptions& options) {
  SimulationOptions o;
  o.integrator = IntegratorKind::RungeKutta4;
  o.dt = options.step_s;
  o.longitudinal = LongitudinalMode::Slip;
  return o;
}

std::array<double, 3> toArray(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

bool finite(const DriverControls& c) {
  return std::isfinite(c.steering) && std::isfinite(c.throttle) && std::isfinite(c.brake);
}

}  // namespace

struct LiveVehicle::Impl {
  VehicleSpec spec;
  Maneuver maneuver;
  SimulationOptions options;
  std::unique_ptr<VehicleRun> run;
  ChannelWorkspace workspace;
  ChannelSample sample;
  VehicleOutputs outputs;
  Vec3 cueing_point = Vec3::Zero();
  double steering_limit = std::numeric_limits<double>::infinity();
  int forward_gears = 0;
  long range_violations = 0;
  std::optional<VehicleRun::RangeViolation> first_range_violation;

  Impl(const std::filesystem::path& vehicle_file, const std::filesystem::path& maneuver_file,
       const LiveVehicleOptions& o)
      : spec(loadVehicleFile(vehicle_file)),
        maneuver(liveManeuver(maneuver_file)),
        options(simulationOptionsFor(o)),
        cueing_point(o.cueing_point_m[0], o.cueing_point_m[1], o.cueing_point_m[2]) {
    const VehicleModelEntry* entry = findVehicleModel(o.model);
    if (!entry)
      throw LiveVehicleError(fmt::format("model '{}': expected one of {}", o.model,
                                         fmt::join(vehicleModelNames(), ", ")));
    if (!cueing_point.allFinite())
      throw LiveVehicleError("the cueing point must be finite, in the chassis frame, m");
    checkSimulationOptions(options);
    run = std::make_unique<VehicleRun>(spec, entry->kind, maneuver, options,
                                       steeringFunctions(*entry, o));
    checkStableStep(*run, options);
    if (!maneuver.torqueSteered())
      steering_limit =
          spec.steering.rack_travel / (maneuver.steering.input == SteeringInput::SteeringWheel
                                           ? spec.steering.rack_pinion_gain
                                           : 1.0);
    if (spec.powertrain && maneuver.throttle)
      forward_gears = static_cast<int>(spec.powertrain->gearbox.ratios.size());
    update();
  }

  /// The outputs at the run's state, after the evaluation simulate's rows make there.
  void update() {
    run->evaluateAtState();
    const VehicleModel& v = run->vehicle();
    const Embedding<double>& system = run->system();
    vehicleChannelSample(v, run->forces(), system, run->qddIndependent(), run->state().t,
                         run->inputs(), workspace, sample);
    const auto& bodies = system.bodies();
    const Eigen::VectorXd &q = system.coordinates(), &qd = system.speeds();
    const BodyMotion<double>& chassis = bodies[static_cast<std::size_t>(v.chassis)];
    const Mat3 to_chassis = chassis.rotation.transpose();
    VehicleOutputs& out = outputs;
    out.time_s = run->state().t;
    out.position_m = toArray(chassis.origin);
    out.roll_rad = q[v.coordinate(VehicleCoordinate::ChassisRoll)];
    out.pitch_rad = q[v.coordinate(VehicleCoordinate::ChassisPitch)];
    out.yaw_rad = q[v.coordinate(VehicleCoordinate::ChassisYaw)];
    out.velocity_mps = toArray(to_chassis * chassis.velocity);
    out.angular_rate_radps = toArray(to_chassis * chassis.omega);
    PointMotion<double> cueing;
    const Vec3 cue = pointAcceleration(bodies, {v.chassis, cueing_point}, workspace.qdd, cueing);
    out.cueing_acceleration_mps2 = toArray(to_chassis * cue);
    out.cueing_specific_force_mps2 = toArray(to_chassis * (cue - v.model.gravity));
    for (std::size_t k = 0; k < 4; ++k) {
      const WheelIndices& w = v.wheels[k];
      const BodyMotion<double>& wheel = bodies[static_cast<std::size_t>(w.body)];
      const Vec3 axis = to_chassis * wheel.rotation * w.spin_axis_in_body;
      WheelOutputs& o = out.wheels[k];
      o.centre_m = toArray(wheel.origin);
      o.steer_rad = std::atan2(-axis.x(), axis.y());
      o.spin_rad = q[w.spin_coordinate];
      o.spin_rate_radps = qd[w.spin_coordinate];
      o.fx_n = sample.fx_n[k];
      o.fy_n = sample.fy_n[k];
      o.fz_n = sample.fz_n[k];
    }
    out.speed_mps = sample.speed_mps;
    out.rack_m = sample.rack_m;
    out.steering_wheel_angle_rad = sample.steering_wheel_angle_rad;
    out.steering_feedback_torque_nm = sample.steering_wheel_torque_nm;
    out.engine_speed_rpm = sample.engine_speed_rpm;
    out.gear = static_cast<int>(sample.gear);
  }

  LiveControls limited(const DriverControls& c) const {
    if (!finite(c))
      throw LiveVehicleError(fmt::format(
          "the driver's inputs must be finite numbers, got steering {}, throttle {}, brake {}",
          c.steering, c.throttle, c.brake));
    // Without a powertrain the gear is not used.
    const bool automatic = c.gear == kGearAutomatic || forward_gears == 0;
    if (!automatic && (c.gear < -1 || c.gear > forward_gears))
      throw LiveVehicleError(
          fmt::format("gear {}: expected -1 (reverse), 0 (neutral), 1 to {} or {} (automatic)",
                      c.gear, forward_gears, kGearAutomatic));
    LiveControls live;
    live.steering = std::clamp(c.steering, -steering_limit, steering_limit);
    live.throttle = std::clamp(c.throttle, 0.0, 1.0);
    live.brake = std::clamp(c.brake, 0.0, 1.0);
    if (!automatic) live.gear = c.gear;
    return live;
  }
};

LiveVehicle::LiveVehicle(const std::filesystem::path& vehicle_file,
                         const std::filesystem::path& maneuver_file,
                         const LiveVehicleOptions& options) {
  try {
    impl_ = std::make_unique<Impl>(vehicle_file, maneuver_file, options);
  } catch (const LiveVehicleError&) {
    throw;
  } catch (const std::exception& e) {
    throw LiveVehicleError(e.what());
  }
}

LiveVehicle::~LiveVehicle() = default;
LiveVehicle::LiveVehicle(LiveVehicle&&) noexcept = default;
LiveVehicle& LiveVehicle::operator=(LiveVehicle&&) noexcept = default;

const VehicleOutputs& LiveVehicle::step(const DriverControls& controls) {
  const LiveControls live = impl_->limited(controls);
  try {
    impl_->run->setLiveControls(live);
    impl_->run->advance(std::numeric_limits<double>::infinity());
    impl_->update();
    if (const auto violation = impl_->run->findRangeViolation()) {
      ++impl_->range_violations;
      if (!impl_->first_range_violation) impl_->first_range_violation = violation;
    }
  } catch (const std::exception& e) {
    throw LiveVehicleError(e.what());
  }
  return impl_->outputs;
}

const VehicleOutputs& LiveVehicle::outputs() const {
  return impl_->outputs;
}

namespace {

AppliedControls fromApplied(const AppliedInputs& a) {
  return {a.t, a.steering, a.throttle, a.brake, a.gear};
}

}  // namespace

AppliedControls LiveVehicle::applied() const {
  return fromApplied(impl_->run->applied());
}

AppliedControls LiveVehicle::appliedNow() const {
  return fromApplied(impl_->run->appliedAt(impl_->run->state().t));
}

AppliedControls LiveVehicle::appliedAhead() const {
  return fromApplied(impl_->run->liveSteeringAhead());
}

long LiveVehicle::rangeViolations() const {
  return impl_->range_violations;
}

std::string LiveVehicle::firstRangeViolation() const {
  return impl_->first_range_violation ? impl_->first_range_violation->text() : std::string();
}

double LiveVehicle::stepSize() const {
  return impl_->options.dt;
}

bool LiveVehicle::torqueSteered() const {
  return impl_->maneuver.torqueSteered();
}

double LiveVehicle::steeringLimit() const {
  return impl_->steering_limit;
}

bool LiveVehicle::hasThrottle() const {
  return impl_->maneuver.usesThrottle();
}

bool LiveVehicle::hasBrake() const {
  return impl_->maneuver.usesBrake();
}

int LiveVehicle::forwardGears() const {
  return impl_->forward_gears;
}

std::vector<std::string> LiveVehicle::channelNames() {
  return simulationChannels();
}

void LiveVehicle::channels(double* values) const {
  const auto& table = channelTable();
  for (std::size_t c = 0; c < table.size(); ++c) values[c] = table[c].extract(impl_->sample);
}

std::string LiveVehicle::steeringColumn() const {
  return dynamics::steeringColumn(impl_->maneuver.steering.input);
}

}  // namespace steercal::realtime

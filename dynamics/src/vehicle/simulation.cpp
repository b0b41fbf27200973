#include "steercal/dynamics/vehicle/simulation.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "steercal/common/atomic_file.hpp"
#include "steercal/common/units.hpp"
#include "steercal/dynamics/vehicle/linear_model.hpp"
#include "steercal/dynamics/vehicle/live_steering.hpp"
#include "steercal/dynamics/vehicle/steering_column.hpp"
#include "steercal/dynamics/vehicle/step_stability.hpp"
#include "steercal/kinematics/corner_solver.hpp"

namespace steercal::dynamics {

const char* integratorName(IntegratorKind kind) {
  return enumName(kIntegratorNames, kind).data();
}

std::vector<double> SimulationResult::column(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) {
      std::vector<double> values;
      values.reserve(rows.size());
      for (const auto& row : rows) values.push_back(row[c]);
      return values;
    }
  throw std::out_of_range("no output channel named '" + name + "'");
}

/// The steering system's channels (docs/vehicle-models.md, "Steering system"). The model's
/// last constraint drives the rack: in angle mode the rack's driving constraint, whose
/// multiplier is the drive's force on the rack; in torque mode the rack–pinion gear, whose
/// multiplier is the pinion's. In angle mode a model without a pinion body adds the
/// pinion's own reaction, I·(θ̈ + α·x̂)/c about its longitudinal axis, so that every model's
/// force holds the same parts in motion, and the driver feels the drive's torque; in torque
/// mode the driver feels the torsion bar's.
void steeringChannels(const VehicleModel& vehicle, const Embedding<double>& system,
                      const Eigen::VectorXd& qdd, ChannelWorkspace& workspace,
                      ChannelSample& sample) {
  const int driver = vehicle.model.constraintEquationCount() - 1;
  const int rack = vehicle.coordinate(VehicleCoordinate::Rack);
  const double c = vehicle.rack_pinion_gain;
  system.constraintMultipliers(qdd, workspace.multipliers, workspace.lambda);
  sample.rack_force_n = system.constraintValues().B(driver, rack) * workspace.lambda[driver];
  if (vehicle.steering_mode == SteeringMode::Torque) {
    const Eigen::VectorXd& q = system.coordinates();
    const Eigen::VectorXd& qd = system.speeds();
    const int wheel = vehicle.coordinate(VehicleCoordinate::SteeringWheel),
              pinion = vehicle.coordinate(VehicleCoordinate::Pinion);
    sample.steering_wheel_angle_rad = q[wheel];
    sample.pinion_angle_rad = q[pinion];
    sample.steering_wheel_torque_nm = SteeringColumnLaw{*vehicle.column}.torsionBarTorque(
        q[wheel] - q[pinion], qd[wheel] - qd[pinion]);
    return;
  }
  sample.steering_wheel_angle_rad = sample.rack_m / c;
  if (vehicle.coordinates.has(VehicleCoordinate::Pinion)) {
    sample.pinion_angle_rad = system.coordinates()[vehicle.coordinate(VehicleCoordinate::Pinion)];
  } else {
    const BodyMotion<double>& chassis = system.bodies()[static_cast<std::size_t>(vehicle.chassis)];
    const double roll_acceleration =
        chassis.rotation.col(0).dot(chassis.W * qdd + chassis.alpha_bias);
    sample.rack_force_n += vehicle.pinion_polar_inertia * (qdd[rack] / c + roll_acceleration) / c;
    sample.pinion_angle_rad = sample.steering_wheel_angle_rad;
  }
  sample.steering_wheel_torque_nm = sample.rack_force_n * c;
}

/// The pedals, and with a throttle the engine's speed, the gear and each driven wheel's
/// torque, from the powertrain's laws at the evaluation's inputs and states.
void powertrainChannels(const VehicleModel& vehicle, const VehicleForces& forces,
                        const Embedding<double>& system, const EvaluationInputs& inputs,
                        ChannelSample& sample) {
  sample.brake = inputs.u[kBrakeInput];
  sample.throttle = inputs.u[kThrottleInput];
  if (!forces.powertrain || inputs.x.size() <= static_cast<std::size_t>(kEngineSpeedState)) return;
  const PowertrainLaw& law = *forces.powertrain;
  const double engine = inputs.x[kEngineSpeedState];
  const int gear = static_cast<int>(inputs.u[kGearInput]);
  const PowertrainLaw::Torques t =
      law.evaluate(sample.throttle, gear, engine,
                   drivenWheelSpin(vehicle, law.spec.front_wheel_drive, system.speeds()));
  sample.engine_speed_rpm = engine / kRadiansPerSecondPerRpm;
  sample.gear = gear;
  for (std::size_t k = 0; k < 4; ++k)
    if (vehicle.wheels[k].front == law.spec.front_wheel_drive)
      sample.drive_torque_nm[k] = 0.5 * t.wheels;
}

Vec3 pointAcceleration(const std::vector<BodyMotion<double>>& bodies, const BodyPoint& point,
                       const Eigen::VectorXd& qdd, PointMotion<double>& p) {
  pointMotion(bodies, point, 0, p, false);
  const BodyMotion<double>& b = bodies[static_cast<std::size_t>(point.body)];
  Vec3 linear = Vec3::Zero(), angular = Vec3::Zero();
  for (int c : *b.support) {  // V and W are zero elsewhere
    linear += b.V.col(c) * qdd[c];
    angular += b.W.col(c) * qdd[c];
  }
  return linear + angular.cross(p.offset) + p.accel_bias;
}

/// One output row at the system's last evaluation.
std::vector<double> vehicleChannels(const VehicleModel& vehicle, const VehicleForces& forces,
                                    const Embedding<double>& system,
                                    const Eigen::VectorXd& qdd_independent, double t,
                                    const EvaluationInputs& inputs) {
  ChannelWorkspace workspace;
  ChannelSample sample;
  vehicleChannelSample(vehicle, forces, system, qdd_independent, t, inputs, workspace, sample);
  return channelRow(sample);
}

void vehicleChannelSample(const VehicleModel& vehicle, const VehicleForces& forces,
                          const Embedding<double>& system, const Eigen::VectorXd& qdd_independent,
                          double t, const EvaluationInputs& inputs, ChannelWorkspace& workspace,
                          ChannelSample& sample) {
  const auto& bodies = system.bodies();
  const Eigen::VectorXd& q = system.coordinates();
  Eigen::VectorXd& qdd = workspace.qdd;
  system.fullAccelerations(qdd_independent, qdd);
  const BodyPoint cg{vehicle.chassis,
                     vehicle.model.bodies()[static_cast<std::size_t>(vehicle.chassis)].com};
  PointMotion<double> c;
  const Mat3& r = bodies[static_cast<std::size_t>(vehicle.chassis)].rotation;
  const Vec3 acceleration = r.transpose() * pointAcceleration(bodies, cg, qdd, c);
  const Vec3 velocity = r.transpose() * c.velocity;
  const Vec3 omega = r.transpose() * bodies[static_cast<std::size_t>(vehicle.chassis)].omega;
  auto steer = [&](std::size_t wheel) {
    const WheelIndices& w = vehicle.wheels[wheel];
    const Vec3 s =
        r.transpose() * bodies[static_cast<std::size_t>(w.body)].rotation * w.spin_axis_in_body;
    return std::atan2(-s.x(), s.y());
  };
  sample = ChannelSample{};
  sample.t_s = t;
  sample.ay_mps2 = acceleration.y();
  sample.yaw_rate_radps = omega.z();
  sample.roll_rate_radps = omega.x();
  sample.roll_rad = q[vehicle.coordinate(VehicleCoordinate::ChassisRoll)];
  sample.sideslip_rad = std::atan2(velocity.y(), velocity.x());
  sample.speed_mps = velocity.norm();
  sample.rack_m = q[vehicle.coordinate(VehicleCoordinate::Rack)];
  sample.delta_fl_rad = steer(0);
  sample.delta_fr_rad = steer(1);
  sample.ax_mps2 = acceleration.x();
  sample.pitch_rad = q[vehicle.coordinate(VehicleCoordinate::ChassisPitch)];
  const ForceInput<double> in{vehicle.model, bodies, q, system.speeds(), t, inputs};
  for (std::size_t k = 0; k < forces.tyres.size(); ++k) {
    const TyreForces<double> f = forces.tyres[k]->evaluate(in);
    sample.fx_n[k] = f.fx;
    sample.fy_n[k] = f.fy;
    sample.fz_n[k] = f.fz;
  }
  for (Side side : kBothSides)
    sample.travel_m[sideIndex(side)] =
        vehicle.wheelHeight(side, q[vehicle.coordinate(lcaAngle(side))]);
  steeringChannels(vehicle, system, qdd, workspace, sample);
  powertrainChannels(vehicle, forces, system, inputs, sample);
  const Vec3 origin = bodies[static_cast<std::size_t>(vehicle.chassis)].origin;
  for (std::size_t k = 2; k < 4; ++k) {
    const WheelIndices& w = vehicle.wheels[k];
    const Vec3 centre = r.transpose() * (bodies[static_cast<std::size_t>(w.body)].origin - origin);
    sample.travel_m[k] = centre.z() - vehicle.designPosition({w.body, Vec3::Zero()}).z();
  }
}

namespace {

std::string stateText(const IntegrationState& s, const std::vector<int>& independent) {
  std::string text;
  for (Eigen::Index i = 0; i < s.q.size(); ++i)
    text += fmt::format("{}q[{}] = {:.6g}, qd = {:.6g}", i ? "; " : "",
                        independent[static_cast<std::size_t>(i)], s.q[i], s.qd[i]);
  return text;
}

}  // namespace

namespace {

RackMotion rackOf(const Maneuver& maneuver, double gain) {
  if (maneuver.live)
    return [input = maneuver.steering.input, gain](double t, ValueView u, double& r, double& rdot,
                                                   double& rddot) {
      r = rdot = rddot = 0.0;
      if (u.size() < kVehicleInputCount) return;  // the static setup: the rack at centre
      const LinearSample s = liveSteeringAt(u, t);
      r = s.value;
      rdot = s.slope;
      steeringToRack(input, gain, r, rdot, rddot);
    };
  if (maneuver.driverSteers())
    return [](double t, ValueView u, double& r, double& rdot, double& rddot) {
      if (u.size() < kVehicleInputCount) {  // the static setup: the rack at centre
        r = rdot = rddot = 0.0;
        return;
      }
      const RackSegment segment{u[kDriverRackTime], u[kDriverRack], u[kDriverRackRate],
                                u[kDriverRackAcceleration]};
      segment.at(t, r, rdot, rddot);
    };
  return [&maneuver, gain](double t, ValueView, double& r, double& rdot, double& rddot) {
    rackMotion(maneuver, gain, t, r, rdot, rddot);
  };
}

}  // namespace

std::shared_ptr<const VehicleModel> buildVehicleForManeuver(
    const VehicleSpec& spec, VehicleModelKind kind, const Maneuver& maneuver,
    const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering) {
  checkManeuverFitsVehicle(maneuver, spec);
  if (maneuver.torqueSteered())
    return std::make_shared<const VehicleModel>(buildTorqueSteeredVehicleModel(
        spec, kind,
        [&maneuver](double t, ValueView u) {
          if (!maneuver.live) return maneuver.steeringWheelTorque(t);
          return u.size() < kVehicleInputCount ? 0.0 : liveSteeringAt(u, t).value;
        },
        steering));
  return std::make_shared<const VehicleModel>(
      buildVehicleModel(spec, kind, rackOf(maneuver, spec.steering.rack_pinion_gain), steering));
}

VehicleRun::VehicleRun(const VehicleSpec& spec, VehicleModelKind kind, const Maneuver& maneuver,
                       const SimulationOptions& options,
                       const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering)
    : maneuver_(maneuver),
      options_(options),
      vehicle_(buildVehicleForManeuver(spec, kind, maneuver_, steering)),
      equilibrium_(solveStaticEquilibrium(spec, *vehicle_, options.longitudinal)),
      system_(vehicle_->model, vehicle_->independent) {
  setUp(spec);
}

VehicleRun::VehicleRun(std::shared_ptr<const VehicleModel> vehicle, const VehicleSpec& spec,
                       const Maneuver& maneuver, const SimulationOptions& options)
    : maneuver_(maneuver),
      options_(options),
      vehicle_(std::move(vehicle)),
      equilibrium_(solveStaticEquilibrium(spec, *vehicle_, options.longitudinal)),
      system_(vehicle_->model, vehicle_->independent) {
  setUp(spec);
}

namespace {

/// The pedals need the tyres' slip mode (in rolling mode the tyres have no slip ratio: a
/// brake or the engine would turn the wheels, not the car) and the vehicle's brakes or
/// powertrain; a throttle replaces the speed hold's hidden drive.
void checkPedals(const Maneuver& maneuver, const VehicleSpec& spec, LongitudinalMode mode) {
  const bool driver = maneuver.driverPedals();
  for (const auto& [pedal, given, has_part, part] :
       {std::tuple{driver ? "brakes (its driver.target_speed works the pedals)" : "brakes",
                   maneuver.usesBrake(), spec.brakes.has_value(),
                   "brakes: {front_max_torque, rear_max_torque}"},
        std::tuple{driver ? "opens the throttle (its driver.target_speed works the pedals)"
                          : "opens the throttle",
                   maneuver.usesThrottle(), spec.powertrain.has_value(),
                   "powertrain: {driven_axle, engine, clutch, gearbox}"}}) {
    if (!given) continue;
    if (mode != LongitudinalMode::Slip)
      throw std::invalid_argument(fmt::format(
          "the maneuver {} {}, which needs the tyres' slip mode (--longitudinal slip): in "
          "rolling mode they have no slip ratio, so a brake or the engine would turn the wheels "
          "and not the car",
          maneuver.source, pedal));
    if (!has_part)
      throw std::invalid_argument(
          fmt::format("the maneuver {} {}, but the vehicle file '{}' has no {}", maneuver.source,
                      pedal, spec.name, part));
  }
  if ((maneuver.throttle || maneuver.brake) && maneuver.speed_hold)
    throw std::invalid_argument(
        "the maneuver " + maneuver.source +
        " has a pedal and speed_hold: true; the speed hold drives the wheels by a force of its "
        "own, which a throttle replaces and a brake would fight, so give one or the other");
  if (maneuver.throttle && maneuver.gear == GearSelector::Manual)
    for (std::size_t i = 0; i < maneuver.manual_gears.size(); ++i)
      if (maneuver.manual_gears[i] > static_cast<int>(spec.powertrain->gearbox.ratios.size()))
        throw std::invalid_argument(fmt::format(
            "{}: manual_gears.gears[{}]: got gear {}; the gearbox has {} forward gears",
            maneuver.source, i, maneuver.manual_gears[i], spec.powertrain->gearbox.ratios.size()));
}

}  // namespace

void VehicleRun::setUp(const VehicleSpec& spec) {
  const VehicleModel& vehicle = *vehicle_;
  const Maneuver& maneuver = maneuver_;
  for (Side side : kBothSides) corners_[sideIndex(side)] = makeCornerGeometry(spec, side);
  lca_rotation_range_ = spec.front.lca_rotation_range;
  front_stops_ = spec.front.stops;
  if (!(options_.dt > 0.0))
    throw std::invalid_argument(fmt::format("the step must be positive, got {:g} s", options_.dt));
  checkPedals(maneuver, spec, options_.longitudinal);
  if (spec.brakes)
    for (std::size_t k = 0; k < 4; ++k)
      brake_torques_[k] =
          vehicle.wheels[k].front ? spec.brakes->front_max_torque : spec.brakes->rear_max_torque;
  ForceOptions force_options{options_.longitudinal, std::nullopt, maneuver.usesThrottle(),
                             maneuver.usesBrake()};
  double total_mass = 0.0;
  for (const Body& b : vehicle.model.bodies()) total_mass += b.mass;
  if (maneuver.speed_hold) {
    const SpeedHold hold{maneuver.initial_speed, 1.0 * total_mass, 0.2 * total_mass};
    force_options.speed_hold = hold;
    state_.z = Eigen::VectorXd::Zero(kSpeedHoldStateCount);
    integrator_inputs_.z_rate = [hold](const IntegrationState&, ValueView u,
                                       Eigen::VectorXd& z_rate) {
      z_rate[kSpeedHoldIntegral] = hold.integralRate(u[kSteeringSpeed]);
    };
  }
  integrator_inputs_.u = u_;
  // The patches start undeflected; the engine's state follows them.
  if (options_.longitudinal == LongitudinalMode::Slip)
    state_.x = Eigen::VectorXd::Zero(kTyreStateCount + (force_options.powertrain ? 1 : 0));
  // A set tuned with the front anti-roll bar brings its own (docs/calibration.md); the bar
  // acts on the LCA angle difference, which is zero at the static equilibrium.
  VehicleSpec with_set = spec;
  if (vehicle.steering[0] && vehicle.steering[0]->front_anti_roll_bar_stiffness)
    with_set.front.anti_roll_bar.stiffness = *vehicle.steering[0]->front_anti_roll_bar_stiffness;
  forces_ = makeVehicleForces(with_set, vehicle, equilibrium_.preloads, force_options);
  for (const auto& element : forces_.elements) system_.addForceElement(element);
  system_.setDecoupled(vehicle.decoupled);
  system_.setCoordinates(equilibrium_.q);
  // At rest at design ride height, then rolling at the initial speed.
  state_.q = equilibrium_.q(vehicle.independent);
  state_.qd = rollingSpeeds(spec, vehicle, equilibrium_, maneuver.initial_speed);
  method_ = options_.integrator == IntegratorKind::ExplicitEuler ? FixedStepMethod::ExplicitEuler
            : options_.integrator == IntegratorKind::SemiImplicitEuler
                ? FixedStepMethod::SemiImplicitEuler
                : FixedStepMethod::RungeKutta4;
  // The first evaluation sees V = 0, as the static setup; outputs from then on see the
  // initial speed, and each step the speed of the evaluation before it.
  system_.accelerations(state_.q, state_.qd, state_.t, qdd_, inputs());
  if (maneuver.course)
    course_.emplace(courseLayout(*maneuver.course, *spec.outline), footprintOf(spec));
  if (maneuver.driver) setUpDriver(spec);
  if (force_options.powertrain) setUpPowertrain(spec);
  u_[kSteeringSpeed] = maneuver.initial_speed;
  applied_ = appliedAt(0.0);
  if (course_) observeCourse();
}

void VehicleRun::observeCourse() {
  const PlanarPose pose = planarPose();
  course_->observe(state_.t, pose.x, pose.y, pose.yaw);
}

void VehicleRun::setUpDriver(const VehicleSpec& spec) {
  const DriverSpec& d = *maneuver_.driver;
  if (options_.integrator == IntegratorKind::Adaptive)
    throw std::invalid_argument(
        maneuver_.source +
        ": the closed-loop driver samples the car at every fixed step, and the adaptive "
        "integrator chooses its own steps; use a fixed-step integrator (rk4)");
  // The arms' lag is advanced once per step with its acceleration held: explicit, and
  // accurate only while ω_b·dt is small.
  const double omega_dt = 2.0 * std::numbers::pi * d.steering_bandwidth * options_.dt;
  if (omega_dt > 0.5)
    throw std::invalid_argument(fmt::format(
        "{}: driver.steering_bandwidth: {:g} Hz at a step of {:g} s is 2π·f·dt = {:.3g}; the "
        "driver's arms are sampled once a step and need 2π·f·dt ≤ 0.5: a lower bandwidth or a "
        "step below {:.3g} s",
        maneuver_.source, d.steering_bandwidth, options_.dt, omega_dt,
        0.5 / (2.0 * std::numbers::pi * d.steering_bandwidth)));
  DriverPath path = d.path_x.empty()
                        ? DriverPath(course_->layout().centre_x, course_->layout().centre_y)
                        : DriverPath(d.path_x, d.path_y);
  // The steady-state bicycle model's understeer gradient, K = m/ℓ·(b/C_f − a/C_r).
  const LinearModelParameters p = linearModelParameters(spec);
  const double wheelbase = p.front_distance + p.rear_distance;
  const double understeer =
      p.mass / wheelbase *
      (p.rear_distance / p.front_cornering - p.front_distance / p.rear_cornering);
  driver_.emplace(d, std::move(path),
                  DriverVehicle{wheelbase, understeer, p.steer_gain, spec.steering.rack_travel});
  driver_state_.last_sample = state_.t;
  driver_->sample(observation(), driver_state_);
  holdDriverRack();
}

void VehicleRun::holdDriverRack() {
  const RackSegment& rack = driver_state_.rack;
  u_[kDriverRackTime] = rack.since;
  u_[kDriverRack] = rack.rack;
  u_[kDriverRackRate] = rack.rate;
  u_[kDriverRackAcceleration] = rack.acceleration;
}

VehicleRun::PlanarPose VehicleRun::planarPose() const {
  const VehicleModel& v = *vehicle_;
  return {state_.q[v.independentIndex(VehicleCoordinate::ChassisX)],
          state_.q[v.independentIndex(VehicleCoordinate::ChassisY)],
          state_.q[v.independentIndex(VehicleCoordinate::ChassisYaw)]};
}

DriverObservation VehicleRun::observation() const {
  const VehicleModel& v = *vehicle_;
  const PlanarPose pose = planarPose();
  const double vx = state_.qd[v.independentIndex(VehicleCoordinate::ChassisX)],
               vy = state_.qd[v.independentIndex(VehicleCoordinate::ChassisY)];
  // Below walking pace the velocity's direction is noise: the driver takes the car's yaw.
  const double speed = std::hypot(vx, vy);
  return {state_.t, pose.x,
          pose.y,   speed > 1.0 ? std::atan2(vy, vx) : pose.yaw,
          speed,    state_.qd[v.independentIndex(VehicleCoordinate::ChassisYaw)]};
}

double VehicleRun::throttleAt(double t) const {
  if (!powertrain_) return 0.0;
  if (maneuver_.live) return live_.throttle;
  return maneuver_.driverPedals() ? driver_state_.throttle : maneuver_.throttleAt(t);
}

double VehicleRun::brakeAt(double t) const {
  if (maneuver_.live) return maneuver_.brake ? live_.brake : 0.0;
  return maneuver_.driverPedals() ? driver_state_.brake : maneuver_.brakeAt(t);
}

void VehicleRun::setLiveControls(const LiveControls& controls) {
  if (!maneuver_.live) throw std::logic_error("setLiveControls on a run without live inputs");
  live_ = controls;
}

void VehicleRun::shiftLiveSteering() {
  // The times as advance() counts them, k·dt, so that they are the record's to the bit.
  const auto at = [this](long k) { return static_cast<double>(k) * options_.dt; };
  u_[kLiveSteeringTime0] = at(steps_);
  u_[kLiveSteering0] = u_[kLiveSteering1];
  u_[kLiveSteeringTime1] = at(steps_ + 1);
  u_[kLiveSteering1] = u_[kLiveSteering2];
  u_[kLiveSteeringTime2] = at(steps_ + 2);
  u_[kLiveSteering2] = live_.steering;
}

AppliedInputs VehicleRun::liveSteeringAhead() const {
  AppliedInputs ahead = appliedAt(state_.t);
  ahead.t = u_[kLiveSteeringTime2];
  ahead.steering = u_[kLiveSteering2];
  return ahead;
}

AppliedInputs VehicleRun::appliedAt(double t) const {
  double steering = 0.0, rate = 0.0, acceleration = 0.0;
  if (maneuver_.live) {
    steering = liveSteeringAt(u_, t).value;
  } else if (driver_) {
    driver_state_.rack.at(t, steering, rate, acceleration);
    steering /= vehicle_->rack_pinion_gain;
  } else {
    maneuver_.steering.evaluate(t, steering, rate, acceleration);
  }
  return {t, steering, throttleAt(t), brakeAt(t), gear_};
}

std::vector<double> VehicleRun::pedalModeRates() const {
  std::vector<double> rates;
  const auto spinInertia = [&](const WheelIndices& w) {
    const Body& b = vehicle_->model.bodies()[static_cast<std::size_t>(w.body)];
    return w.spin_axis_in_body.dot(b.inertia * w.spin_axis_in_body);
  };
  if (maneuver_.usesBrake())
    for (std::size_t k = 0; k < 4; ++k)
      rates.push_back(brake_torques_[k] /
                      (kBrakeStandstillSpin * spinInertia(vehicle_->wheels[k])));
  if (powertrain_) {
    // The engaged clutch's slope between the engine and the driven wheels turning freely,
    // through the largest ratio (open differential: each wheel takes half the torque).
    double ratio = std::abs(powertrain_->overallRatio(-1));
    for (int g = 1; g <= static_cast<int>(powertrain_->spec.gearbox.ratios.size()); ++g)
      ratio = std::max(ratio, std::abs(powertrain_->overallRatio(g)));
    double wheels = 0.0;
    for (const WheelIndices& w : vehicle_->wheels)
      if (w.front == powertrain_->spec.front_wheel_drive) wheels += spinInertia(w);
    rates.push_back(powertrain_->spec.clutch.capacity / PowertrainLaw::kClutchSlipSpeed *
                    (1.0 / powertrain_->spec.engine.inertia + ratio * ratio / wheels));
  }
  return rates;
}

double VehicleRun::drivenSpin() const {
  // From the state, not the last evaluation's speeds (a step's last stage, or an output
  // row's), so that the schedule sees the same spin however the rows are taken.
  double sum = 0.0;
  for (WheelPosition p : kWheelPositions)
    if (vehicle_->wheels[static_cast<std::size_t>(p)].front == powertrain_->spec.front_wheel_drive)
      sum += state_.qd[vehicle_->independentIndex(wheelSpin(p))];
  return 0.5 * sum;
}

void VehicleRun::setUpPowertrain(const VehicleSpec& spec) {
  powertrain_.emplace(PowertrainLaw{*spec.powertrain});
  gear_ = 1;
  for (int up = nextGear(); up != gear_; up = nextGear()) gear_ = up;  // the initial speed's
  const double engine = powertrain_->overallRatio(gear_) * drivenSpin();
  state_.x[kEngineSpeedState] = std::max(spec.powertrain->engine.idle_speed, engine);
  u_[kGearInput] = gear_;
  u_[kThrottleInput] = throttleAt(0.0);
  system_.accelerations(state_.q, state_.qd, state_.t, qdd_, inputs());
}

int VehicleRun::nextGear() const {
  if (maneuver_.live && live_.gear) return *live_.gear;
  // A shift takes its effect through the clutch's slip; the schedule waits this long
  // between shifts, so that it acts on the speeds that follow one.
  constexpr double kShiftInterval = 0.5;  // s
  switch (maneuver_.gear) {
    case GearSelector::Neutral:
      return 0;
    case GearSelector::Reverse:
      return -1;
    case GearSelector::Manual:
      return maneuver_.manualGearAt(state_.t);
    case GearSelector::Drive:
      break;
  }
  if (state_.t - last_shift_ < kShiftInterval) return gear_;
  return powertrain_->scheduledGear(std::max(gear_, 1), drivenSpin());
}

EvaluationInputs VehicleRun::inputs() const {
  return {u_, state_.z, state_.x};
}

void VehicleRun::applyInputs() {
  // u held over the step: the speed of the last evaluation.
  u_[kSteeringSpeed] = forwardSpeed(*vehicle_, system_.bodies());
  if (maneuver_.live) shiftLiveSteering();
  if (driver_) {
    if (state_.t > driver_state_.last_sample) driver_->sample(observation(), driver_state_);
    holdDriverRack();
  }
  u_[kBrakeInput] = brakeAt(state_.t);
  if (powertrain_) {
    const int gear = nextGear();
    if (gear != gear_) last_shift_ = state_.t;
    gear_ = gear;
    u_[kGearInput] = gear_;
    u_[kThrottleInput] = throttleAt(state_.t);
  }
  applied_ = appliedAt(state_.t);
}

void VehicleRun::advance(double until) {
  applyInputs();
  const double t0 = state_.t;
  try {
    if (options_.integrator == IntegratorKind::Adaptive) {
      integrateAdaptive(system_, state_, until, options_.adaptive, statistics_, {},
                        integrator_inputs_);
    } else {
      // Time as k·dt, not a running sum, so that samples land exactly on the maneuver's
      // corners (a ramp's start) whatever the rounding.
      const bool full = until - t0 >= options_.dt;
      const double t_end = full ? static_cast<double>(steps_ + 1) * options_.dt : until;
      step(system_, state_, std::min(options_.dt, until - t0), method_, statistics_, workspace_,
           integrator_inputs_, t_end);
      if (full) ++steps_;
    }
  } catch (const std::runtime_error& e) {
    throw stopped(e);
  }
  for (Eigen::Index i = 0; i < state_.q.size(); ++i)
    if (!std::isfinite(state_.q[i]) || !std::isfinite(state_.qd[i]))
      throw SimulationError(fmt::format("Model {} diverged at t = {:.6g} s; state: {}",
                                        vehicleModelName(vehicle_->kind), state_.t,
                                        stateText(state_, system_.independent()).c_str()));
  const Eigen::VectorXd& q = system_.coordinates();
  if (std::abs(q[vehicle_->coordinate(VehicleCoordinate::ChassisRoll)]) > 1.0 ||
      std::abs(q[vehicle_->coordinate(VehicleCoordinate::ChassisPitch)]) > 1.0)
    throw SimulationError(fmt::format(
        "Model {} diverged at t = {:.6g} s: the chassis rolled or pitched beyond 1 rad; state: {}",
        vehicleModelName(vehicle_->kind), state_.t,
        stateText(state_, system_.independent()).c_str()));
  if (course_) observeCourse();
}

SimulationError VehicleRun::stopped(const std::runtime_error& e) const {
  const std::optional<std::string> reach = cornerBeyondReach();
  return SimulationError(fmt::format("Model {} stopped at t = {:.6g} s: {}{}; state: {}",
                                     vehicleModelName(vehicle_->kind), state_.t,
                                     reach ? *reach + "; " : "", e.what(),
                                     stateText(state_, system_.independent()).c_str()));
}

namespace {

/// What most likely took a corner beyond its linkage's reach, from its travel.
std::string likelyCause(double travel, const SuspensionStopsSpec& stops) {
  const bool rebound = travel < 0.0;
  const std::optional<TravelStopSpec>& stop = rebound ? stops.rebound : stops.bump;
  const std::string key = rebound ? "front.stops.rebound" : "front.stops.bump";
  const std::string motion = rebound ? "drooped" : "rose";
  if (!stop)
    return fmt::format(
        "the wheel {} further than its linkage allows, and nothing stops it: give the car a "
        "{} stop ({}), or stiffer springs",
        motion, rebound ? "rebound" : "bump", key);
  return fmt::format(
      "the wheel {} beyond its {} stop (gap {:.4g} m), which was too far or too soft to hold "
      "it: a smaller {}.gap or a stiffer {}.force, or stiffer springs",
      motion, rebound ? "rebound" : "bump", stop->gap, key, key);
}

}  // namespace

std::optional<std::string> VehicleRun::cornerBeyondReach() const {
  const VehicleModel& v = *vehicle_;
  const double rack = system_.coordinates()[v.coordinate(VehicleCoordinate::Rack)];
  for (Side side : kBothSides) {
    const Eigen::Index k = v.independentIndex(lcaAngle(side));
    for (double ahead : {0.0, options_.dt}) {
      const double angle = state_.q[k] + ahead * state_.qd[k], travel = v.wheelHeight(side, angle);
      CornerSolver solver(corners_[sideIndex(side)]);
      const CornerPose<double> pose = solver.solve(rack, travel);
      if (pose.ok()) continue;
      // The LCA angle's sign for bump is the side's: positive on the left.
      const double bump_angle = side == Side::Left ? angle : -angle;
      return fmt::format(
          "the front {} corner is at the edge of its linkage's reach{}: wheel travel z = {:.4g} m "
          "(LCA angle {:.3g} deg of bump, its range ±{:.3g} deg), rack r = {:.4g} m: {}; likely "
          "cause: {}",
          sideName(side), ahead > 0.0 ? " a step ahead" : "", travel,
          bump_angle / kRadiansPerDegree, lca_rotation_range_ / kRadiansPerDegree, rack,
          pose.reason.empty() ? std::string(statusWord(pose.status)) : pose.reason,
          likelyCause(travel, front_stops_));
    }
  }
  return std::nullopt;
}

void VehicleRun::evaluateAtState() {
  try {
    system_.accelerations(state_.q, state_.qd, state_.t, qdd_, inputs());
  } catch (const std::runtime_error& e) {
    throw stopped(e);
  }
}

std::vector<double> VehicleRun::channels() {
  evaluateAtState();
  return vehicleChannels(*vehicle_, forces_, system_, qdd_, state_.t, inputs());
}

Eigen::VectorXcd VehicleRun::linearizedEigenvalues() {
  // ẋ = f(x) in x = (q_i, q̇_i, and the force elements' first-order states), whose rates
  // come with every evaluation.
  const Eigen::Index n = state_.q.size(), m = state_.x.size();
  Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(2 * n + m, 2 * n + m);
  jacobian.block(0, n, n, n).setIdentity();  // d(q̇)/d(q̇)
  Eigen::VectorXd q = state_.q, qd = state_.qd, x = state_.x, qdd;
  const auto rates = [&](Eigen::VectorXd& out) {
    system_.accelerations(q, qd, state_.t, qdd, {u_, state_.z, x});
    out.resize(n + m);
    out << qdd, system_.stateRates();
  };
  Eigen::VectorXd plus, minus;
  for (Eigen::Index k = 0; k < 2 * n + m; ++k) {
    double& value = k < n ? q[k] : k < 2 * n ? qd[k - n] : x[k - 2 * n];
    const double x0 = value, h = 1e-6 * (1.0 + std::abs(x0));
    try {
      value = x0 + h;
      rates(plus);
      value = x0 - h;
      rates(minus);
    } catch (const std::runtime_error& e) {
      throw stopped(e);
    }
    value = x0;
    jacobian.col(k).tail(n + m) = (plus - minus) / (2.0 * h);
  }
  system_.accelerations(state_.q, state_.qd, state_.t, qdd_, inputs());  // back to the state
  return Eigen::EigenSolver<Eigen::MatrixXd>(jacobian, false).eigenvalues();
}

std::optional<VehicleRun::RangeViolation> VehicleRun::findRangeViolation() const {
  if (!vehicleModel(vehicle_->kind).needs_coefficients) return std::nullopt;
  const Eigen::VectorXd& q = system_.coordinates();
  const double speed = forwardSpeed(*vehicle_, system_.bodies());
  for (Side side : kBothSides) {
    const WheelSteeringFunctions& f = *vehicle_->steering[sideIndex(side)];
    const double z = vehicle_->wheelHeight(side, q[vehicle_->coordinate(lcaAngle(side))]),
                 r = q[vehicle_->coordinate(VehicleCoordinate::Rack)],
                 phi = q[vehicle_->coordinate(VehicleCoordinate::ChassisRoll)];
    std::array<const fit::SteeringFunction*, 5> functions{&f.delta, &f.gamma};
    if (f.wheel_centre)
      for (std::size_t k = 0; k < 3; ++k) functions[2 + k] = &(*f.wheel_centre)[k];
    for (const fit::SteeringFunction* function : functions) {
      if (function == nullptr) break;
      if (!function->covers(z, r, phi, speed))
        return RangeViolation{state_.t, side, z, r, phi, speed};
    }
  }
  return std::nullopt;
}

std::string VehicleRun::RangeViolation::text() const {
  return fmt::format(
      "t = {:.4g} s: the {} front wheel left its coefficient files' validity range at z = "
      "{:.4g} m, r = {:.4g} m, roll = {:.4g} rad, speed = {:.4g} m/s",
      t, std::string(sideName(side)).c_str(), z, rack, roll, speed);
}

std::optional<std::string> VehicleRun::rangeViolation() const {
  const auto violation = findRangeViolation();
  if (!violation) return std::nullopt;
  return violation->text();
}

namespace {

/// The output interval of a run, 0.01 s for the adaptive method when none is set.
double outputInterval(const SimulationOptions& options) {
  if (options.output_interval > 0.0) return options.output_interval;
  return options.integrator == IntegratorKind::Adaptive ? 0.01 : options.dt;
}

}  // namespace

// An explicit fixed step must keep the model's decaying modes decaying, at the initial
// state (step_stability.hpp): at 50 ms Model 1's wheel hop grows under RK4, and Newton
// then fails mid-run; a step just inside that would run and give nonsense.
void checkStableStep(VehicleRun& run, const SimulationOptions& options) {
  if (options.integrator != IntegratorKind::RungeKutta4 &&
      options.integrator != IntegratorKind::ExplicitEuler)
    return;
  const ExplicitMethod method = options.integrator == IntegratorKind::RungeKutta4
                                    ? ExplicitMethod::RungeKutta4
                                    : ExplicitMethod::Euler;
  const Eigen::VectorXcd lambda = run.linearizedEigenvalues();
  std::vector<std::complex<double>> modes(lambda.data(), lambda.data() + lambda.size());
  const std::vector<double> pedals = run.pedalModeRates();
  for (double rate : pedals) modes.emplace_back(-rate, 0.0);
  if (stableAtStep(modes, method, options.dt)) return;
  const double limit = largestStableStep(modes, method);
  std::complex<double> fastest;
  for (const auto& l : modes)
    if (l.real() < 0.0 && std::abs(l) > std::abs(fastest)) fastest = l;
  throw std::invalid_argument(fmt::format(
      "the step {:g} s is beyond Model {}'s stability limit at its initial state{}: {} is stable "
      "up to {:.3g} s for the model's decaying modes (the fastest: lambda = {:.4g} {:+.4g}i "
      "1/s), and a larger step gives a diverging run or plausible-looking nonsense; use a "
      "smaller step (for a loop at a rate, 1/step: above {:.4g} Hz)",
      options.dt, vehicleModelName(run.vehicle().kind),
      pedals.empty() ? "" : " or with its pedals pressed (brakes on, clutch engaged)",
      integratorName(options.integrator), limit, fastest.real(), fastest.imag(), 1.0 / limit));
}

namespace {

/// The run through its maneuver, with the output rows every interval.
SimulationResult simulateRun(VehicleRun& run, const Maneuver& maneuver,
                             const SimulationOptions& options, const RowSink& sink,
                             const InputSink& input_sink) {
  const VehicleModelKind kind = run.vehicle().kind;
  SimulationResult result;
  result.columns = simulationChannels();
  result.equilibrium = run.equilibrium();
  checkStableStep(run, options);
  const bool adaptive = options.integrator == IntegratorKind::Adaptive;
  const double interval = outputInterval(options);
  if (auto aliasing = outputAliasingWarning(maneuver, options)) {
    result.warnings.push_back(std::move(*aliasing));
    ++result.warning_count;
  }
  auto record = [&]() {
    std::vector<double> row = run.channels();
    for (std::size_t c = 0; c < row.size(); ++c)
      if (!std::isfinite(row[c]))
        throw SimulationError(
            fmt::format("Model {}: channel {} is not finite at t = {:.6g} s; state: {}",
                        vehicleModelName(kind), result.columns[c].c_str(), run.state().t,
                        stateText(run.state(), run.system().independent()).c_str()));
    if (sink) {
      sink(row);
    } else {
      result.rows.push_back(std::move(row));
    }
  };
  record();
  double next_output = interval;
  const double end = maneuver.duration;
  while (run.state().t < end - 1e-12) {
    run.advance(adaptive ? std::min(end, next_output) : end);
    if (input_sink) input_sink(run.applied());
    if (static_cast<double>(run.statistics().steps) > options.max_steps)
      throw SimulationError(
          fmt::format("Model {} stopped at t = {:.6g} s after {} steps, the limit (raise it with "
                      "--max-steps): the steps averaged {:.3g} s",
                      vehicleModelName(kind), run.state().t, run.statistics().steps,
                      run.state().t / static_cast<double>(run.statistics().steps)));
    if (const auto violation = run.rangeViolation()) {
      if (options.range_policy == RangePolicy::Stop) throw SimulationError(*violation);
      ++result.warning_count;
      if (result.warnings.size() < SimulationResult::kMaxKeptWarnings)
        result.warnings.push_back(*violation);
    }
    if (run.state().t >= next_output - 1e-9 * interval || run.state().t >= end - 1e-12) {
      record();
      next_output += interval;
    }
  }
  if (input_sink) {
    // The end time's, so that a replay's straight lines reach the last step's end.
    input_sink(run.appliedAt(run.state().t));
  }
  result.statistics = run.statistics();
  if (run.course()) {
    result.course = run.course()->result();
    result.course_name = run.course()->layout().name;
  }
  return result;
}

}  // namespace

void checkSimulationOptions(const SimulationOptions& options) {
  if (!(options.dt > 0.0) || !std::isfinite(options.dt))
    throw std::invalid_argument(
        fmt::format("the step must be positive and finite, got {:g} s", options.dt));
  if (!std::isfinite(options.output_interval) || options.output_interval < 0.0)
    throw std::invalid_argument(
        fmt::format("the output interval must be zero (every step) or positive, got {:g} s",
                    options.output_interval));
  if (options.integrator == IntegratorKind::Adaptive || options.output_interval == 0.0) return;
  const double steps = options.output_interval / options.dt, whole = std::round(steps);
  if (whole < 1.0 || std::abs(steps - whole) > 1e-9 * steps)
    throw std::invalid_argument(fmt::format(
        "the output interval {:g} s is not a whole number of steps of {:g} s, so the output "
        "rows would fall at uneven times; use a multiple of the step, such as {:g} s",
        options.output_interval, options.dt, options.dt * std::max(1.0, whole)));
}

namespace {

/// A sine steer at or above the step's Nyquist frequency 1/(2 dt) is sampled at the same
/// phase every step (at f = 1/(2 dt), at its zeros): the run would steer by an alias, or
/// not at all.
void checkSineSampling(const Maneuver& maneuver, const SimulationOptions& options) {
  const InputProfile& s = maneuver.steering;
  if (s.shape != SteeringShape::Sine || options.integrator == IntegratorKind::Adaptive) return;
  const double nyquist = 0.5 / options.dt;
  if (s.frequency < nyquist) return;
  throw std::invalid_argument(fmt::format(
      "the sine steer of {} at {:g} Hz is at or above the Nyquist frequency of the step of {:g} "
      "s ({:g} Hz): the steps would sample an alias of it, not the sine; take a step below {:g} "
      "s (and ten or more steps per period for an accurate run)",
      maneuver.source, s.frequency, options.dt, nyquist, 0.5 / s.frequency));
}

}  // namespace

std::optional<std::string> outputAliasingWarning(const Maneuver& maneuver,
                                                 const SimulationOptions& options) {
  const InputProfile& s = maneuver.steering;
  const double interval = outputInterval(options);
  if (s.shape != SteeringShape::Sine || s.frequency < 0.5 / interval) return std::nullopt;
  return fmt::format(
      "the output rows, every {:g} s, sample the {:g} Hz sine steer below its Nyquist rate: the "
      "CSV shows an alias of the motion (the run itself is not affected); set --output-dt "
      "below {:g} s",
      interval, s.frequency, 0.5 / s.frequency);
}

SimulationWork estimateSimulationWork(const Maneuver& maneuver, const SimulationOptions& options) {
  const bool adaptive = options.integrator == IntegratorKind::Adaptive;
  const double interval = outputInterval(options);
  SimulationWork work;
  work.steps = adaptive ? 0.0 : std::ceil(maneuver.duration / options.dt);
  work.rows = std::ceil(maneuver.duration / interval) + 1.0;
  return work;
}

void checkManeuverFitsVehicle(const Maneuver& maneuver, const VehicleSpec& spec) {
  if (maneuver.course && !spec.outline)
    throw std::invalid_argument(fmt::format(
        "{}: course: the lanes are checked on the body's outline seen from above, and the "
        "vehicle '{}' has none: give it outline: {{overall_width, front_overhang, "
        "rear_overhang}} (docs/vehicle-file.md)",
        maneuver.source, spec.name));
  if (maneuver.torqueSteered()) {
    for (const auto& [key, given] :
         {std::pair{"steering.column", spec.steering.column.has_value()},
          std::pair{"steering.rack_end_stop", spec.steering.rack_end_stop.has_value()}})
      if (!given)
        throw std::invalid_argument(fmt::format(
            "{}: steering.input: steering_wheel_torque steers in torque mode, by the driver's "
            "torque on a steering wheel, a torsion bar and a free rack; the vehicle '{}' has no "
            "{} for it (docs/vehicle-file.md)",
            maneuver.source, spec.name, key));
    return;
  }
  const LargestRack largest = largestRack(maneuver, spec.steering.rack_pinion_gain);
  const double travel = spec.steering.rack_travel;
  if (largest.rack <= travel) return;
  throw std::invalid_argument(
      fmt::format("{}: {}: the maneuver moves the rack {:g} m from centre, beyond the vehicle's "
                  "steering.rack_travel of {:g} m each way: the rack would leave its housing",
                  maneuver.source, largest.key, largest.rack, travel));
}

void checkSimulationWork(const Maneuver& maneuver, const SimulationOptions& options) {
  checkSineSampling(maneuver, options);
  const SimulationWork work = estimateSimulationWork(maneuver, options);
  const std::string run = fmt::format("{:g} s of maneuver ({}) at a step of {:g} s",
                                      maneuver.duration, maneuver.source, options.dt);
  if (work.steps > options.max_steps)
    throw std::invalid_argument(fmt::format(
        "{} is {:.3g} steps; the limit is {:.3g} steps (raise it with --max-steps, or take a "
        "larger step)",
        run, work.steps, options.max_steps));
  // A row is about 420 bytes of CSV (channels.hpp's columns at 10 digits).
  if (work.rows > options.max_rows)
    throw std::invalid_argument(fmt::format(
        "{} writes {:.3g} rows, about {:.3g} GB of CSV; the limit is {:.3g} rows (raise it with "
        "--max-rows, or set a longer --output-dt)",
        run, work.rows, work.rows * 420e-9, options.max_rows));
}

SimulationResult simulate(
    const VehicleSpec& spec, VehicleModelKind kind, const Maneuver& maneuver,
    const SimulationOptions& options,
    const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering,
    const RowSink& sink, const InputSink& inputs) {
  checkSimulationOptions(options);
  checkSimulationWork(maneuver, options);
  VehicleRun run(spec, kind, maneuver, options, steering);
  return simulateRun(run, maneuver, options, sink, inputs);
}

SimulationResult simulate(std::shared_ptr<const VehicleModel> vehicle, const VehicleSpec& spec,
                          const Maneuver& maneuver, const SimulationOptions& options,
                          const RowSink& sink, const InputSink& inputs) {
  checkSimulationOptions(options);
  checkSimulationWork(maneuver, options);
  VehicleRun run(std::move(vehicle), spec, maneuver, options);
  return simulateRun(run, maneuver, options, sink, inputs);
}

std::string simulationCsvHeader(const std::vector<std::string>& columns) {
  std::string text;
  for (std::size_t c = 0; c < columns.size(); ++c) text += (c ? "," : "") + columns[c];
  return text + "\n";
}

std::string simulationCsvRow(const std::vector<double>& row) {
  std::string text;
  for (std::size_t c = 0; c < row.size(); ++c)
    text += fmt::format(c ? fmt::runtime(",{:.10g}") : fmt::runtime("{:.10g}"), row[c]);
  return text + "\n";
}

std::string simulationCsv(const SimulationResult& result) {
  std::string text = simulationCsvHeader(result.columns);
  for (const auto& row : result.rows) text += simulationCsvRow(row);
  return text;
}

void writeSimulationCsv(const SimulationResult& result, const std::filesystem::path& path) {
  writeFileAtomically(path, simulationCsv(result));
}

}  // namespace steercal::dynamics

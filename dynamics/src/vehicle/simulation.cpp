#include "steercal/dynamics/vehicle/simulation.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "steercal/common/atomic_file.hpp"
#include "steercal/common/format.hpp"

namespace steercal::dynamics {

const char* integratorName(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::ExplicitEuler: return "euler";
    case IntegratorKind::SemiImplicitEuler: return "semi-euler";
    case IntegratorKind::RungeKutta4: return "rk4";
    case IntegratorKind::Adaptive: return "adaptive";
  }
  return "?";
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

namespace {

}  // namespace

std::vector<std::string> simulationChannels() {
  std::vector<std::string> names = {"t_s",      "ay_mps2",   "yaw_rate_radps", "roll_rate_radps", "roll_rad",
                                    "sideslip_rad", "speed_mps", "rack_m",    "delta_fl_rad",    "delta_fr_rad",
                                    "ax_mps2",  "pitch_rad"};
  for (WheelPosition p : kWheelPositions)
    for (const char* force : {"fx", "fy", "fz"}) names.push_back(std::string(force) + "_" + wheelPositionName(p) + "_n");
  for (WheelPosition p : kWheelPositions) names.push_back(std::string("travel_") + wheelPositionName(p) + "_m");
  return names;
}

namespace {

}  // namespace

/// One output row at the system's last evaluation.
std::vector<double> vehicleChannels(const VehicleModel& vehicle, const VehicleForces& forces, const Embedding<double>& system,
                             const Eigen::VectorXd& qdd_independent, double t) {
  const auto& bodies = system.bodies();
  const Eigen::VectorXd& q = system.coordinates();
  Eigen::VectorXd qdd;
  system.fullAccelerations(qdd_independent, qdd);
  const int n = vehicle.model.coordinateCount();
  const BodyPoint cg{vehicle.chassis, vehicle.model.bodies()[static_cast<std::size_t>(vehicle.chassis)].com};
  const PointMotion<double> c = pointMotion(bodies, cg, n);
  const Mat3& r = bodies[static_cast<std::size_t>(vehicle.chassis)].rotation;
  const Vec3 acceleration = r.transpose() * (c.V * qdd + c.accel_bias);
  const Vec3 velocity = r.transpose() * c.velocity;
  const Vec3 omega = r.transpose() * bodies[static_cast<std::size_t>(vehicle.chassis)].omega;
  auto steer = [&](std::size_t wheel) {
    const WheelIndices& w = vehicle.wheels[wheel];
    const Vec3 s = r.transpose() * bodies[static_cast<std::size_t>(w.body)].rotation * w.spin_axis_in_body;
    return std::atan2(-s.x(), s.y());
  };
  std::vector<double> row = {t,
                             acceleration.y(),
                             omega.z(),
                             omega.x(),
                             q[vehicle.coordinate(VehicleCoordinate::ChassisRoll)],
                             std::atan2(velocity.y(), velocity.x()),
                             velocity.norm(),
                             q[vehicle.coordinate(VehicleCoordinate::Rack)],
                             steer(0),
                             steer(1),
                             acceleration.x(),
                             q[vehicle.coordinate(VehicleCoordinate::ChassisPitch)]};
  const ForceInput<double> in{vehicle.model, bodies, q, system.speeds(), t};
  for (const auto& tyre : forces.tyres) {
    const TyreForces<double> f = tyre->evaluate(in);
    row.insert(row.end(), {f.fx, f.fy, f.fz});
  }
  for (Side side : kBothSides) row.push_back(vehicle.wheelHeight(side, q[vehicle.coordinate(lcaAngle(side))]));
  const Vec3 origin = bodies[static_cast<std::size_t>(vehicle.chassis)].origin;
  for (std::size_t k = 2; k < 4; ++k) {
    const WheelIndices& w = vehicle.wheels[k];
    const Vec3 centre = r.transpose() * (bodies[static_cast<std::size_t>(w.body)].origin - origin);
    row.push_back(centre.z() - vehicle.designPosition({w.body, Vec3::Zero()}).z());
  }
  return row;
}

namespace {

std::string stateText(const IntegrationState& s, const std::vector<int>& independent) {
  std::string text;
  for (Eigen::Index i = 0; i < s.q.size(); ++i)
    text += formatted("%sq[%d] = %.6g, qd = %.6g", i ? "; " : "", independent[static_cast<std::size_t>(i)], s.q[i], s.qd[i]);
  return text;
}

}  // namespace

namespace {

RackMotion rackOf(const Maneuver& maneuver, double gain) {
  return [&maneuver, gain](double t, double& r, double& rdot, double& rddot) { rackMotion(maneuver, gain, t, r, rdot, rddot); };
}

}  // namespace

VehicleRun::VehicleRun(const VehicleSpec& spec, VehicleModelKind kind, const Maneuver& maneuver,
                       const SimulationOptions& options,
                       const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering)
    : maneuver_(maneuver),
      options_(options),
      vehicle_(buildVehicleModel(spec, kind, rackOf(maneuver_, spec.steering.rack_pinion_gain), steering)),
      equilibrium_(solveStaticEquilibrium(spec, vehicle_, options.longitudinal)),
      system_(vehicle_.model, vehicle_.independent) {
  if (!(options.dt > 0.0)) throw std::invalid_argument(formatted("the step must be positive, got %g s", options.dt));
  ForceOptions force_options{options.longitudinal, nullptr};
  double total_mass = 0.0;
  for (const Body& b : vehicle_.model.bodies()) total_mass += b.mass;
  if (maneuver.speed_hold)
    speed_hold_ = force_options.speed_hold =
        std::make_shared<SpeedHold>(SpeedHold{maneuver.initial_speed, 1.0 * total_mass, 0.2 * total_mass, 0.0});
  forces_ = makeVehicleForces(spec, vehicle_, equilibrium_.preloads, force_options);
  for (const auto& element : forces_.elements) system_.addForceElement(element);
  system_.setDecoupled(vehicle_.decoupled);
  system_.setCoordinates(equilibrium_.q);
  // At rest at design ride height, then rolling at the initial speed.
  state_ = {0.0, equilibrium_.q(vehicle_.independent), Eigen::VectorXd::Zero(static_cast<Eigen::Index>(vehicle_.independent.size()))};
  state_.qd = rollingSpeeds(spec, vehicle_, equilibrium_, maneuver.initial_speed);
  method_ = options.integrator == IntegratorKind::ExplicitEuler       ? FixedStepMethod::ExplicitEuler
            : options.integrator == IntegratorKind::SemiImplicitEuler ? FixedStepMethod::SemiImplicitEuler
                                                                       : FixedStepMethod::RungeKutta4;
  system_.accelerations(state_.q, state_.qd, state_.t);
  *vehicle_.steering_speed = maneuver.initial_speed;
}

void VehicleRun::advance(double until) {
  const double speed = forwardSpeed(vehicle_, system_.bodies());
  *vehicle_.steering_speed = speed;
  const double t0 = state_.t;
  try {
    if (options_.integrator == IntegratorKind::Adaptive)
      integrateAdaptive(system_, state_, until, options_.adaptive, statistics_);
    else {
      const bool full = until - t0 >= options_.dt;
      step(system_, state_, std::min(options_.dt, until - t0), method_, statistics_);
      // Time as k·dt, not a running sum, so that samples land exactly on the maneuver's
      // corners (a ramp's start) whatever the rounding.
      state_.t = full ? static_cast<double>(++steps_) * options_.dt : until;
    }
  } catch (const std::runtime_error& e) {
    throw stopped(e);
  }
  if (speed_hold_) speed_hold_->advance(speed, state_.t - t0);
  for (Eigen::Index i = 0; i < state_.q.size(); ++i)
    if (!std::isfinite(state_.q[i]) || !std::isfinite(state_.qd[i]))
      throw SimulationError(formatted("Model %s diverged at t = %.6g s; state: %s", vehicleModelName(vehicle_.kind), state_.t,
                                      stateText(state_, system_.independent()).c_str()));
  const Eigen::VectorXd& q = system_.coordinates();
  if (std::abs(q[vehicle_.coordinate(VehicleCoordinate::ChassisRoll)]) > 1.0 ||
      std::abs(q[vehicle_.coordinate(VehicleCoordinate::ChassisPitch)]) > 1.0)
    throw SimulationError(formatted("Model %s diverged at t = %.6g s: the chassis rolled or pitched beyond 1 rad; state: %s",
                                    vehicleModelName(vehicle_.kind), state_.t, stateText(state_, system_.independent()).c_str()));
}

SimulationError VehicleRun::stopped(const std::runtime_error& e) const {
  return SimulationError(formatted("Model %s stopped at t = %.6g s: %s; state: %s", vehicleModelName(vehicle_.kind), state_.t, e.what(),
                                   stateText(state_, system_.independent()).c_str()));
}

std::vector<double> VehicleRun::channels() {
  try {
    system_.accelerations(state_.q, state_.qd, state_.t, qdd_);
  } catch (const std::runtime_error& e) {
    throw stopped(e);
  }
  return vehicleChannels(vehicle_, forces_, system_, qdd_, state_.t);
}

std::optional<std::string> VehicleRun::rangeViolation() const {
  if (!vehicleModel(vehicle_.kind).needs_coefficients) return std::nullopt;
  const Eigen::VectorXd& q = system_.coordinates();
  for (Side side : kBothSides) {
    const WheelSteeringFunctions& f = *vehicle_.steering[sideIndex(side)];
    const double z = vehicle_.wheelHeight(side, q[vehicle_.coordinate(lcaAngle(side))]),
                 r = q[vehicle_.coordinate(VehicleCoordinate::Rack)], phi = q[vehicle_.coordinate(VehicleCoordinate::ChassisRoll)];
    for (const fit::SteeringFunction* function : {&f.delta, &f.gamma}) {
      const bool inside = function->z_range.contains(z) && function->r_range.contains(r) &&
                          (!function->phi_range || function->phi_range->contains(phi));
      if (!inside)
        return formatted("t = %.4g s: the %s front wheel left its coefficient files' validity range at z = %.4g m, "
                         "r = %.4g m, roll = %.4g rad",
                         state_.t, std::string(sideName(side)).c_str(), z, r, phi);
    }
  }
  return std::nullopt;
}

SimulationResult simulate(const VehicleSpec& spec, VehicleModelKind kind, const Maneuver& maneuver,
                          const SimulationOptions& options,
                          const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering) {
  VehicleRun run(spec, kind, maneuver, options, steering);
  SimulationResult result;
  result.columns = simulationChannels();
  result.equilibrium = run.equilibrium();
  const bool adaptive = options.integrator == IntegratorKind::Adaptive;
  const double interval = options.output_interval > 0.0 ? options.output_interval : (adaptive ? 0.01 : options.dt);
  auto record = [&]() {
    std::vector<double> row = run.channels();
    for (std::size_t c = 0; c < row.size(); ++c)
      if (!std::isfinite(row[c]))
        throw SimulationError(formatted("Model %s: channel %s is not finite at t = %.6g s; state: %s", vehicleModelName(kind),
                                        result.columns[c].c_str(), run.state().t,
                                        stateText(run.state(), run.system().independent()).c_str()));
    result.rows.push_back(std::move(row));
  };
  record();
  double next_output = interval;
  const double end = maneuver.duration;
  while (run.state().t < end - 1e-12) {
    run.advance(adaptive ? std::min(end, next_output) : end);
    if (const auto violation = run.rangeViolation()) {
      if (options.range_policy == RangePolicy::Stop) throw SimulationError(*violation);
      if (result.warnings.size() < 20) result.warnings.push_back(*violation);
    }
    if (run.state().t >= next_output - 1e-9 * interval || run.state().t >= end - 1e-12) {
      record();
      next_output += interval;
    }
  }
  result.statistics = run.statistics();
  return result;
}

std::string simulationCsv(const SimulationResult& result) {
  std::string text;
  for (std::size_t c = 0; c < result.columns.size(); ++c) text += (c ? "," : "") + result.columns[c];
  text += "\n";
  for (const auto& row : result.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) text += formatted(c ? ",%.10g" : "%.10g", row[c]);
    text += "\n";
  }
  return text;
}

void writeSimulationCsv(const SimulationResult& result, const std::filesystem::path& path) {
  writeFileAtomically(path, simulationCsv(result));
}

}  // namespace steercal::dynamics

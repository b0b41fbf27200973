#include "steercal/dynamics/vehicle/simulation.hpp"

#include <cmath>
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

/// One output row at the system's last evaluation.
std::vector<double> channels(const VehicleModel& vehicle, const VehicleForces& forces, const Embedding<double>& system,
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
                             q[3],
                             std::atan2(velocity.y(), velocity.x()),
                             velocity.norm(),
                             q[vehicle.rack_coordinate],
                             steer(0),
                             steer(1),
                             acceleration.x(),
                             q[4]};
  const ForceInput<double> in{vehicle.model, bodies, q, system.speeds(), t};
  for (const auto& tyre : forces.tyres) {
    const TyreForces<double> f = tyre->evaluate(in);
    row.insert(row.end(), {f.fx, f.fy, f.fz});
  }
  for (Side side : kBothSides) row.push_back(vehicle.wheelHeight(side, q[vehicle.lca_coordinate[sideIndex(side)]]));
  const Vec3 origin = bodies[static_cast<std::size_t>(vehicle.chassis)].origin;
  for (std::size_t k = 2; k < 4; ++k) {
    const WheelIndices& w = vehicle.wheels[k];
    const Vec3 centre = r.transpose() * (bodies[static_cast<std::size_t>(w.body)].origin - origin);
    row.push_back(centre.z() - vehicle.designPosition({w.body, Vec3::Zero()}).z());
  }
  return row;
}

std::string stateText(const IntegrationState& s, const std::vector<int>& independent) {
  std::string text;
  for (Eigen::Index i = 0; i < s.q.size(); ++i)
    text += formatted("%sq[%d] = %.6g, qd = %.6g", i ? "; " : "", independent[static_cast<std::size_t>(i)], s.q[i], s.qd[i]);
  return text;
}

}  // namespace

SimulationResult simulate(const VehicleSpec& spec, VehicleModelKind kind, const Maneuver& maneuver,
                          const SimulationOptions& options,
                          const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering) {
  if (!(options.dt > 0.0)) throw std::invalid_argument(formatted("the step must be positive, got %g s", options.dt));
  const double gain = spec.steering.rack_pinion_gain;
  RackMotion rack = [&maneuver, gain](double t, double& r, double& rdot, double& rddot) {
    rackMotion(maneuver, gain, t, r, rdot, rddot);
  };
  const VehicleModel vehicle = buildVehicleModel(spec, kind, rack, steering);
  SimulationResult result;
  result.columns = simulationChannels();
  result.equilibrium = solveStaticEquilibrium(spec, vehicle, options.longitudinal);

  ForceOptions force_options{options.longitudinal, nullptr};
  double total_mass = 0.0;
  for (const Body& b : vehicle.model.bodies()) total_mass += b.mass;
  if (maneuver.speed_hold)
    force_options.speed_hold = std::make_shared<SpeedHold>(SpeedHold{maneuver.initial_speed, 1.0 * total_mass, 0.2 * total_mass, 0.0});
  const VehicleForces forces = makeVehicleForces(spec, vehicle, result.equilibrium.preloads, force_options);
  Embedding<double> system(vehicle.model, vehicle.independent);
  for (const auto& element : forces.elements) system.addForceElement(element);
  system.setDecoupled(vehicle.decoupled);
  system.setCoordinates(result.equilibrium.q);

  // At rest at design ride height, then rolling at the initial speed.
  IntegrationState state{0.0, result.equilibrium.q(vehicle.independent), Eigen::VectorXd::Zero(static_cast<Eigen::Index>(vehicle.independent.size()))};
  state.qd[0] = maneuver.initial_speed;
  for (std::size_t k = 0; k < 4; ++k) {
    const WheelIndices& w = vehicle.wheels[k];
    const double radius = (w.front ? spec.tyres.front : spec.tyres.rear).unloaded_radius - result.equilibrium.tyre_deflection[k];
    for (std::size_t i = 0; i < vehicle.independent.size(); ++i)
      if (vehicle.independent[i] == w.spin_coordinate) state.qd[static_cast<Eigen::Index>(i)] = maneuver.initial_speed / radius;
  }

  const bool adaptive = options.integrator == IntegratorKind::Adaptive;
  const double interval = options.output_interval > 0.0 ? options.output_interval : (adaptive ? 0.01 : options.dt);
  const FixedStepMethod method = options.integrator == IntegratorKind::ExplicitEuler ? FixedStepMethod::ExplicitEuler
                                 : options.integrator == IntegratorKind::SemiImplicitEuler ? FixedStepMethod::SemiImplicitEuler
                                                                                            : FixedStepMethod::RungeKutta4;
  Eigen::VectorXd qdd;
  auto record = [&]() {
    system.accelerations(state.q, state.qd, state.t, qdd);
    std::vector<double> row = channels(vehicle, forces, system, qdd, state.t);
    for (std::size_t c = 0; c < row.size(); ++c)
      if (!std::isfinite(row[c]))
        throw SimulationError(formatted("Model %s: channel %s is not finite at t = %.6g s; state: %s", vehicleModelName(kind),
                                        result.columns[c].c_str(), state.t, stateText(state, system.independent()).c_str()));
    result.rows.push_back(std::move(row));
  };
  auto checkRanges = [&]() {
    if (kind != VehicleModelKind::Model4) return;
    const Eigen::VectorXd& q = system.coordinates();
    for (Side side : kBothSides) {
      const WheelSteeringFunctions& f = *vehicle.steering[sideIndex(side)];
      const double z = vehicle.wheelHeight(side, q[vehicle.lca_coordinate[sideIndex(side)]]), r = q[vehicle.rack_coordinate], phi = q[3];
      for (const fit::SteeringFunction* function : {&f.delta, &f.gamma}) {
        const bool inside = function->z_range.contains(z) && function->r_range.contains(r) &&
                            (!function->phi_range || function->phi_range->contains(phi));
        if (inside) continue;
        const std::string message = formatted("t = %.4g s: the %s front wheel left its coefficient files' validity range at "
                                              "z = %.4g m, r = %.4g m, roll = %.4g rad",
                                              state.t, std::string(sideName(side)).c_str(), z, r, phi);
        if (options.range_policy == RangePolicy::Stop) throw SimulationError(message);
        if (result.warnings.size() < 20) result.warnings.push_back(message);
        return;
      }
    }
  };
  const double forward = maneuver.initial_speed;
  *vehicle.steering_speed = forward;
  try {
    record();
    double next_output = interval;
    const double end = maneuver.duration;
    while (state.t < end - 1e-12) {
      const double speed = forwardSpeed(vehicle, system.bodies());
      *vehicle.steering_speed = speed;
      const double t0 = state.t;
      if (adaptive) {
        integrateAdaptive(system, state, std::min(end, next_output), options.adaptive, result.statistics);
      } else {
        step(system, state, std::min(options.dt, end - state.t), method, result.statistics);
      }
      if (force_options.speed_hold) force_options.speed_hold->advance(speed, state.t - t0);
      for (Eigen::Index i = 0; i < state.q.size(); ++i)
        if (!std::isfinite(state.q[i]) || !std::isfinite(state.qd[i]))
          throw SimulationError(formatted("Model %s diverged at t = %.6g s; state: %s", vehicleModelName(kind), state.t,
                                          stateText(state, system.independent()).c_str()));
      if (std::abs(system.coordinates()[3]) > 1.0 || std::abs(system.coordinates()[4]) > 1.0)
        throw SimulationError(formatted("Model %s diverged at t = %.6g s: the chassis rolled or pitched beyond 1 rad; state: %s",
                                        vehicleModelName(kind), state.t, stateText(state, system.independent()).c_str()));
      checkRanges();
      if (state.t >= next_output - 1e-9 * interval || state.t >= end - 1e-12) {
        record();
        next_output += interval;
      }
    }
  } catch (const SimulationError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw SimulationError(formatted("Model %s stopped at t = %.6g s: %s; state: %s", vehicleModelName(kind), state.t, e.what(),
                                    stateText(state, system.independent()).c_str()));
  }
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

#include "steercal/dynamics/vehicle/static_equilibrium.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace steercal::dynamics {

namespace {

constexpr int kUnknowns = 7;  // chassis z, φ, θ; spring preloads front L, R, rear L, R
// The coordinates the first unknowns place, and the generalized forces that must vanish.
constexpr std::size_t kPlacedCount = 3;
constexpr std::array<VehicleCoordinate, kPlacedCount> kPlaced = {
    VehicleCoordinate::ChassisZ, VehicleCoordinate::ChassisRoll, VehicleCoordinate::ChassisPitch};
constexpr std::array<VehicleCoordinate, kUnknowns> kBalanced = {
    VehicleCoordinate::ChassisZ,    VehicleCoordinate::ChassisRoll, VehicleCoordinate::ChassisPitch,
    VehicleCoordinate::LcaLeft,     VehicleCoordinate::LcaRight,    VehicleCoordinate::RearAxleZ,
    VehicleCoordinate::RearAxleRoll};

struct Evaluation {
  Eigen::Matrix<double, kUnknowns, 1> residual;
  Eigen::VectorXd q;
  VehicleForces forces;
};

SpringPreloads preloadsOf(const Eigen::Matrix<double, kUnknowns, 1>& u) {
  return {{u[3], u[4]}, {u[5], u[6]}};
}

}  // namespace

StaticEquilibrium solveStaticEquilibrium(const VehicleSpec& spec, const VehicleModel& vehicle,
                                         LongitudinalMode mode) {
  const Model& model = vehicle.model;
  // The independent coordinates whose generalized forces must vanish: chassis z, φ, θ, the
  // LCA angles, the axle's bounce and roll.
  const std::vector<int>& independent = vehicle.independent;
  std::array<Eigen::Index, kUnknowns> balanced{};
  for (std::size_t k = 0; k < kUnknowns; ++k) balanced[k] = vehicle.independentIndex(kBalanced[k]);
  std::array<int, kPlacedCount> placed{};
  for (std::size_t k = 0; k < kPlacedCount; ++k) placed[k] = vehicle.coordinate(kPlaced[k]);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.coordinateCount());
  // At rest: C_r(V) at V = 0.
  const std::array<double, kVehicleInputCount> speed_zero{};
  const EvaluationInputs at_rest{speed_zero, {}, {}};
  auto evaluate = [&](const Eigen::Matrix<double, kUnknowns, 1>& u) {
    Evaluation e;
    e.forces = makeVehicleForces(spec, vehicle, preloadsOf(u), {mode, std::nullopt});
    Embedding<double> system(model, independent);
    for (const auto& element : e.forces.elements) system.addForceElement(element);
    for (std::size_t k = 0; k < kPlacedCount; ++k) q[placed[k]] = u[static_cast<Eigen::Index>(k)];
    system.setCoordinates(q);
    const Eigen::VectorXd qi = q(independent), zero = Eigen::VectorXd::Zero(qi.size());
    system.accelerations(qi, zero, 0.0, at_rest);
    q = system.coordinates();  // keep the solved dependents as the next warm start
    e.q = q;
    for (int k = 0; k < kUnknowns; ++k)
      e.residual[k] = system.reducedRightHandSide()[balanced[static_cast<std::size_t>(k)]];
    return e;
  };

  // Starting guess from the axle loads: CG position and tyre rates.
  const double g = -model.gravity.z();
  double mass = 0.0, moment_x = 0.0;
  for (std::size_t k = 0; k < model.bodies().size(); ++k) {
    const Body& b = model.bodies()[k];
    mass += b.mass;
    moment_x += b.mass * vehicle.designPosition({static_cast<int>(k), b.com}).x();
  }
  const double rear_x =
      vehicle.model.bodies()[static_cast<std::size_t>(vehicle.rear_axle)].joint.origin.x();
  const double rear_share = (moment_x / mass) / rear_x;
  const double front_load = 0.5 * mass * g * (1.0 - rear_share),
               rear_load = 0.5 * mass * g * rear_share;
  const double front_deflection = front_load / spec.tyres.front.vertical_stiffness;
  const double rear_deflection = rear_load / spec.tyres.rear.vertical_stiffness;
  // With R = Ry(θ), a chassis point (x, 0, 0) rises by −x·sin θ.
  const double front_height = spec.tyres.front.unloaded_radius - front_deflection;
  const double rear_height = spec.tyres.rear.unloaded_radius - rear_deflection;
  Eigen::Matrix<double, kUnknowns, 1> u;
  u << front_height, 0.0, std::asin((front_height - rear_height) / rear_x), -front_load,
      -front_load, -rear_load, -rear_load;

  StaticEquilibrium result;
  const double tolerance = 1e-9 * mass * g;
  Evaluation e = evaluate(u);
  for (int iteration = 0;; ++iteration) {
    result.residual = e.residual.lpNorm<Eigen::Infinity>();
    result.iterations = iteration;
    if (result.residual <= tolerance) break;
    if (iteration == 30 || !std::isfinite(result.residual))
      throw std::runtime_error(fmt::format(
          "static setup of Model {} did not converge: a generalized force of {:.3g} is left "
          "after {} Newton iterations",
          vehicleModelName(vehicle.kind), result.residual, iteration));
    // Newton with a central-difference Jacobian; the problem is nearly linear.
    Eigen::Matrix<double, kUnknowns, kUnknowns> jacobian;
    const Eigen::VectorXd warm = q;
    for (int k = 0; k < kUnknowns; ++k) {
      const double h = k < 3 ? 1e-6 : 1e-2;
      Eigen::Matrix<double, kUnknowns, 1> plus = u, minus = u;
      plus[k] += h;
      minus[k] -= h;
      q = warm;
      const auto rp = evaluate(plus).residual;
      q = warm;
      const auto rm = evaluate(minus).residual;
      jacobian.col(k) = (rp - rm) / (2.0 * h);
    }
    q = warm;
    u -= jacobian.fullPivLu().solve(e.residual);
    e = evaluate(u);
  }
  result.q = e.q;
  result.preloads = preloadsOf(u);
  // The wheel loads and deflections at rest, for the report and the rolling radii.
  Embedding<double> system(model, independent);
  for (const auto& element : e.forces.elements) system.addForceElement(element);
  system.setCoordinates(result.q);
  system.accelerations(result.q(independent),
                       Eigen::VectorXd::Zero(static_cast<Eigen::Index>(independent.size())), 0.0,
                       at_rest);
  const ForceInput<double> in{model, system.bodies(), system.coordinates(), system.speeds(),
                              0.0,   at_rest};
  for (std::size_t k = 0; k < 4; ++k) {
    const TyreForces<double> f = e.forces.tyres[k]->evaluate(in);
    result.wheel_load[k] = f.fz;
    result.tyre_deflection[k] = f.deflection;
  }
  return result;
}

Eigen::VectorXd rollingSpeeds(const VehicleSpec& spec, const VehicleModel& vehicle,
                              const StaticEquilibrium& rest, double speed) {
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(vehicle.independent.size()));
  qd[vehicle.independentIndex(VehicleCoordinate::ChassisX)] = speed;
  for (WheelPosition p : kWheelPositions) {
    const std::size_t k = static_cast<std::size_t>(p);
    const WheelIndices& w = vehicle.wheels[k];
    const double radius =
        (w.front ? spec.tyres.front : spec.tyres.rear).unloaded_radius - rest.tyre_deflection[k];
    qd[vehicle.independentIndex(wheelSpin(p))] = speed / radius;
  }
  return qd;
}

}  // namespace steercal::dynamics

// The driver's pedals (docs/vehicle-models.md, "Brakes"): full braking from 100 km/h on
// μ = 0.9 stops the car within 10 % of v²/(2a), a computed in the test from the brake
// torques, the tyre limit and the load transfer; and the car then stays stopped, without
// chattering, on the slip mode's transient tyres.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "steercal/dynamics/vehicle/simulation.hpp"
#include "vehicle_fixtures.hpp"

namespace steercal::dynamics {
namespace {

using steercal::testing::functionsOf;
using steercal::testing::referenceCar;

/// Straight ahead from 100 km/h, the brake ramped to full over 0.5–0.7 s and held.
Maneuver fullBraking() {
  return parseManeuverText(
      "schema: steercal.maneuver/1\n"
      "initial_speed_kph: 100\n"
      "duration: 7.0\n"
      "steering: {input: rack, shape: ramp_step, start: 0.5, end: 0.7, value: 0.0}\n"
      "brake: {shape: ramp_step, start: 0.5, end: 0.7, value: 1.0}\n",
      "full-braking.yaml");
}

/// The deceleration the brakes and tyres allow, m/s²: each axle brakes with the lesser of
/// its brakes' force at the loaded radius and μ times its load, which the deceleration moves
/// forward by M·a·h/L; a fixed point, as a = (F_f + F_r)/M.
double estimatedDeceleration(const VehicleSpec& spec, const VehicleModel& vehicle,
                             const StaticEquilibrium& rest) {
  std::vector<RigidBodySpec> parts;
  for (std::size_t k = 0; k < vehicle.model.bodies().size(); ++k) {
    const Body& b = vehicle.model.bodies()[k];
    parts.push_back({b.mass, vehicle.designPosition({static_cast<int>(k), b.com}), b.inertia});
  }
  const RigidBodySpec car = combineBodies(parts);
  const double radius = spec.tyres.front.unloaded_radius - rest.tyre_deflection[0];
  const double height = car.cg.z() + radius;  // the chassis origin is at the wheel centres
  const double wheelbase = -vehicle.designPosition({vehicle.rear_axle, Vec3::Zero()}).x();
  const double front_load = rest.wheel_load[0] + rest.wheel_load[1],
               rear_load = rest.wheel_load[2] + rest.wheel_load[3];
  const double mu = spec.tyres.front.friction_coefficient;
  double a = 0.0;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double transfer = car.mass * a * height / wheelbase;
    const double front = std::min(2.0 * spec.brakes->front_max_torque / radius,
                                  mu * (front_load + transfer)),
                 rear = std::min(2.0 * spec.brakes->rear_max_torque / radius,
                                 mu * (rear_load - transfer));
    a = (front + rear) / car.mass;
  }
  return a;
}

// The stopping distance from full brake, against v²/(2a) at the speed the brake reached full;
// then the car stays stopped: still, and no tyre force chattering.
TEST(Brakes, FullBrakingStopsWithinTenPercentOfTheEstimateAndStaysStopped) {
  VehicleSpec spec = referenceCar();
  spec.tyres.front.friction_coefficient = spec.tyres.rear.friction_coefficient = 0.9;
  const Maneuver m = fullBraking();
  SimulationOptions options;
  options.longitudinal = LongitudinalMode::Slip;
  options.output_interval = 0.01;
  for (VehicleModelKind kind : {VehicleModelKind::Model1, VehicleModelKind::Model4k}) {
    const SimulationResult r = simulate(spec, kind, m, options, functionsOf(kind));
    const VehicleModel vehicle = buildVehicleModel(
        spec, kind, [](double, double& x, double& v, double& a) { x = v = a = 0.0; },
        functionsOf(kind));
    const double a = estimatedDeceleration(spec, vehicle, r.equilibrium);
    const std::vector<double> t = r.column("t_s"), v = r.column("speed_mps"),
                              fx = r.column("fx_fl_n");
    std::size_t full = 0, stopped = 0;
    while (t[full] < 0.7 - 1e-9) ++full;
    double distance = 0.0;
    for (stopped = full; stopped + 1 < t.size() && v[stopped] > 0.01; ++stopped)
      distance += 0.5 * (v[stopped] + v[stopped + 1]) * (t[stopped + 1] - t[stopped]);
    const double estimate = v[full] * v[full] / (2.0 * a);
    fmt::print(
        "Model {} braking from {:.2f} m/s: {:.2f} m against v²/(2a) = {:.2f} m (a = {:.3f} "
        "m/s²), stopped at {:.2f} s\n",
        vehicleModelName(kind), v[full], distance, estimate, a, t[stopped]);
    EXPECT_NEAR(distance / estimate, 1.0, 0.10) << "Model " << vehicleModelName(kind);
    // Stopped, the car rocks back on its suspension; after that, for the last second, it is
    // still: it moves less than 0.1 mm, and the front tyre's force has settled.
    ASSERT_LT(t[stopped], t.back() - 2.0);
    double fastest = 0.0, moved = 0.0, force_swing = 0.0;
    for (std::size_t i = t.size() - 100; i + 1 < t.size(); ++i) {
      fastest = std::max(fastest, std::abs(v[i]));
      moved += 0.5 * (v[i] + v[i + 1]) * (t[i + 1] - t[i]);
      force_swing = std::max(force_swing, std::abs(fx[i] - fx.back()));
    }
    fmt::print(
        "  in the last second: speed up to {:.3g} m/s, moved {:.3g} m, the front left "
        "tyre's force within {:.3g} N of {:.4g} N\n",
        fastest, moved, force_swing, fx.back());
    EXPECT_LT(std::abs(moved), 1e-4) << "m: the car creeps";
    EXPECT_LT(force_swing, 1.0) << "N: the tyre force chatters at standstill";
  }
}

}  // namespace
}  // namespace steercal::dynamics

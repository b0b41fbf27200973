// Torque mode (docs/vehicle-models.md, "Steering system"): the driver's torque on a steering
// wheel, a torsion bar down to the pinion, and a free rack with friction and end stops. Driven
// by the torque angle mode reports, it must retrace angle mode's run; it must mirror; Model 4k
// must follow Model 1 in it, the rack's generalized force coming out of Kane's equations
// through the steered wheels' Jacobian; the rack must stop at its end stops; and without
// dissipation it must conserve energy.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "steercal/common/pchip.hpp"
#include "steercal/dynamics/vehicle/simulation.hpp"
#include "vehicle_fixtures.hpp"

namespace steercal::dynamics {
namespace {

using steercal::testing::channelError;
using steercal::testing::functionsOf;
using steercal::testing::referenceCar;
using steercal::testing::referenceManeuver;

/// A maneuver steered by the steering-wheel torque of a table (N·m at each time).
Maneuver torqueTable(const Maneuver& base, const std::vector<double>& times,
                     const std::vector<double>& torques) {
  Maneuver m = base;
  m.steering = InputProfile{};
  m.steering.input = SteeringInput::SteeringWheelTorque;
  m.steering.shape = SteeringShape::Table;
  m.steering.table_times = times;
  m.steering.table_values = torques;
  m.steering.table = NaturalCubicSpline(times, torques);
  return m;
}

/// The bundled torque step, `torque` N·m ramped in over 0.5–0.7 s.
Maneuver torqueStep(double torque, double duration, double speed_kph) {
  Maneuver m = loadManeuverFile(steercal::testing::kManeuvers + "torque-step-100kph.yaml");
  m.steering.value = torque;
  m.duration = duration;
  m.initial_speed = speed_kph / 3.6;
  return m;
}

SimulationOptions everyStep(double dt) {
  SimulationOptions options;
  options.dt = dt;
  return options;
}

double largestMagnitude(const std::vector<double>& v) {
  double largest = 0.0;
  for (double x : v) largest = std::max(largest, std::abs(x));
  return largest;
}

/// The reference maneuver's 6 mm of rack as a smooth step: a quintic from 0.5 s to 0.9 s,
/// as a table every 10 ms. The ramp's corners would move the rack's speed in an instant, by
/// an impulse that no sampled torque holds.
Maneuver smoothRackStep() {
  Maneuver m = referenceManeuver();
  m.duration = 3.0;
  m.steering = InputProfile{};
  m.steering.shape = SteeringShape::Table;
  for (int k = 0; k <= 300; ++k) {
    const double t = 0.01 * k, s = std::clamp((t - 0.5) / 0.4, 0.0, 1.0);
    m.steering.table_times.push_back(t);
    m.steering.table_values.push_back(-0.006 * s * s * s * (10.0 - 15.0 * s + 6.0 * s * s));
  }
  m.steering.table = NaturalCubicSpline(m.steering.table_times, m.steering.table_values);
  return m;
}

struct ReplayErrors {
  double rack = 0.0, pinion = 0.0, ay = 0.0, yaw_rate = 0.0, roll = 0.0, torsion_bar = 0.0;
  double worstMotion() const { return std::max({rack, pinion, ay, yaw_rate, roll}); }
};

/// Model 1 in angle mode on the smooth step, then in torque mode driven by the torque angle
/// mode reported: each channel's RMS difference over its peak. The torsion bar carries what
/// the driver applies less the steering wheel's own inertial torque, J·θ̈ (θ̈ by central
/// differences of angle mode's pinion angle, every step).
ReplayErrors replayErrors(const VehicleSpec& spec) {
  const Maneuver angle = smoothRackStep();
  const SimulationOptions options = everyStep(1e-3);
  const SimulationResult a = simulate(spec, VehicleModelKind::Model1, angle, options);
  const std::vector<double> applied = a.column("steering_wheel_torque_nm");
  const SimulationResult b = simulate(spec, VehicleModelKind::Model1,
                                      torqueTable(angle, a.column("t_s"), applied), options);
  const std::vector<double> pinion = a.column("pinion_angle_rad");
  std::vector<double> torsion_bar = applied;
  const double inertia = spec.steering.column->steering_wheel_inertia;
  for (std::size_t i = 1; i + 1 < pinion.size(); ++i)
    torsion_bar[i] -= inertia * (pinion[i + 1] - 2.0 * pinion[i] + pinion[i - 1]) / 1e-6;
  const auto error = [&](const char* channel) {
    return channelError(b.column(channel), a.column(channel)).relative();
  };
  ReplayErrors e{error("rack_m"),
                 error("pinion_angle_rad"),
                 error("ay_mps2"),
                 error("yaw_rate_radps"),
                 error("roll_rad"),
                 channelError(b.column("steering_wheel_torque_nm"), torsion_bar).relative()};
  fmt::print(
      "torque mode replaying angle mode, torsion bar {:g} N·m/rad: RMS of peak rack {:.3g}, "
      "pinion {:.3g}, ay {:.3g}, yaw rate {:.3g}, roll {:.3g}, torsion bar's torque {:.3g}\n",
      spec.steering.column->torsion_bar_stiffness, e.rack, e.pinion, e.ay, e.yaw_rate, e.roll,
      e.torsion_bar);
  return e;
}

// Angle mode reports the torque a driver must apply to make the rack follow the maneuver;
// applied in torque mode, that torque must make the rack follow it. The two differ by the
// torsion bar's compliance, which angle mode does not have, and by nothing else: the
// difference falls in proportion as the bar is stiffened. (The rack's friction, which
// angle mode leaves out, is off.)
TEST(TorqueMode, DrivenByTheTorqueAngleModeReportsItRetracesAngleMode) {
  VehicleSpec spec = referenceCar();
  spec.steering.column->rack_friction = 0.0;
  const ReplayErrors car = replayErrors(spec);
  EXPECT_LT(car.rack, 0.02);
  EXPECT_LT(car.pinion, 0.02);
  for (double e : {car.ay, car.yaw_rate, car.roll}) EXPECT_LT(e, 0.01);
  EXPECT_LT(car.torsion_bar, 0.01);
  spec.steering.column->torsion_bar_stiffness *= 10.0;
  const ReplayErrors stiff = replayErrors(spec);
  EXPECT_GT(car.worstMotion() / stiff.worstMotion(), 7.0) << "not the bar's compliance";
  EXPECT_LT(stiff.torsion_bar, 0.2 * car.torsion_bar);
}

// Torque mode must mirror: a torque to the left and the same to the right give mirrored runs,
// the steering's channels included.
TEST(TorqueMode, LeftAndRightTorquesMirror) {
  const SimulationOptions options = everyStep(2e-3);
  const SimulationResult a =
      simulate(referenceCar(), VehicleModelKind::Model1, torqueStep(2.0, 2.0, 100), options);
  const SimulationResult b =
      simulate(referenceCar(), VehicleModelKind::Model1, torqueStep(-2.0, 2.0, 100), options);
  for (const char* channel :
       {"ay_mps2", "yaw_rate_radps", "roll_rad", "rack_m", "rack_force_n",
        "steering_wheel_angle_rad", "steering_wheel_torque_nm", "pinion_angle_rad"}) {
    const std::vector<double> va = a.column(channel), vb = b.column(channel);
    double worst = 0.0;
    for (std::size_t i = 0; i < va.size(); ++i) worst = std::max(worst, std::abs(va[i] + vb[i]));
    EXPECT_LT(worst, 1e-6 * largestMagnitude(va)) << channel;
  }
}

// Model 4k has no tie rods: the torque reaches its wheels only through Kane's equations, as
// the generalized force on the rack of the steered wheels' Jacobian. Free, its rack must move
// as Model 1's.
TEST(TorqueMode, Model4kFollowsModel1) {
  const Maneuver m = torqueStep(2.0, 3.0, 100);
  const SimulationOptions options = everyStep(1e-3);
  const SimulationResult one = simulate(referenceCar(), VehicleModelKind::Model1, m, options);
  const SimulationResult four = simulate(referenceCar(), VehicleModelKind::Model4k, m, options,
                                         functionsOf(VehicleModelKind::Model4k));
  for (const char* channel : {"rack_m", "steering_wheel_angle_rad", "ay_mps2", "yaw_rate_radps",
                              "rack_force_n", "steering_wheel_torque_nm"}) {
    const auto e = channelError(four.column(channel), one.column(channel));
    fmt::print("Model 4k against Model 1 in torque mode, {}: {:.3g} RMS of peak {:.4g}\n", channel,
               e.relative(), e.peak);
    EXPECT_LT(e.relative(), 0.01) << channel;
  }
}

// Turned hard at parking speed, the rack runs to its end stop and rests there: beyond
// rack_travel, by less than the compression at which the stop alone would hold all the
// pinion pushes with (at lock the wheels' own loads resist the turn too), still, and with the
// torsion bar carrying the driver's torque.
TEST(TorqueMode, TheRackStopsAtItsEndStops) {
  const VehicleSpec& spec = referenceCar();
  const double torque = 15.0;
  const SimulationResult r =
      simulate(spec, VehicleModelKind::Model1, torqueStep(torque, 3.0, 10), everyStep(1e-3));
  const std::vector<double> t = r.column("t_s"), rack = r.column("rack_m");
  const TravelStopSpec& stop = *spec.steering.rack_end_stop;
  const double pushed =
      (1.0 + spec.steering.column->power_assist_gain) * torque / spec.steering.rack_pinion_gain;
  const PchipInterpolant table(stop.compression, stop.force);
  double holding = 0.0;  // the compression at which the stop alone holds `pushed`
  for (double f = 0.0, slope = 0.0; f < pushed; holding += 1e-6) table.evaluate(holding, f, slope);
  const double largest = largestMagnitude(rack);
  fmt::print(
      "rack at lock: {:.3f} mm against its travel of {:.3f} mm; {:.3f} mm would hold "
      "{:.0f} N\n",
      1e3 * largest, 1e3 * stop.gap, 1e3 * (stop.gap + holding), pushed);
  EXPECT_GT(largest, stop.gap) << "the stop was not reached";
  EXPECT_LT(largest, stop.gap + holding);
  const std::size_t last = rack.size() - 1, second_before = last - 1000;
  EXPECT_LT(std::abs(rack[last] - rack[second_before]) / (t[last] - t[second_before]), 1e-4)
      << "m/s: the rack still moves";
  EXPECT_NEAR(r.column("steering_wheel_torque_nm")[last], torque, 1e-3 * torque);
}

// Without dissipation (the car's dampers, the tyres' lateral and rolling losses, the column's
// damping, friction and assist off, the end stops undamped) torque mode conserves energy, the
// end stops' included: the rack is sent at 0.4 m/s into a stop, the steering wheel spinning.
TEST(TorqueMode, ConservesEnergyWithoutDissipation) {
  VehicleSpec spec = steercal::testing::conservativeCar();
  SteeringColumnSpec& column = *spec.steering.column;
  column.torsion_bar_damping = column.rack_friction = column.power_assist_gain = 0.0;
  spec.steering.rack_end_stop->damping = 0.0;
  spec.steering.rack_end_stop->gap = 0.002;  // reached within the second
  for (VehicleModelKind kind : {VehicleModelKind::Model1, VehicleModelKind::Model4k}) {
    const VehicleModel v = buildTorqueSteeredVehicleModel(
        spec, kind, [](double, ValueView) { return 0.0; }, functionsOf(kind));
    Eigen::VectorXd qd = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(v.independent.size()));
    qd[v.independentIndex(VehicleCoordinate::ChassisX)] = 10.0;
    for (WheelPosition p : kWheelPositions) qd[v.independentIndex(wheelSpin(p))] = 10.0 / 0.284;
    qd[v.independentIndex(VehicleCoordinate::Rack)] = 0.4;
    qd[v.independentIndex(VehicleCoordinate::SteeringWheel)] = 20.0;
    const auto coarse = steercal::testing::energyDrift(spec, v, 2e-3, qd),
               fine = steercal::testing::energyDrift(spec, v, 1e-3, qd);
    // Against the steering's own energy at the start: the rack's and the wheel's motion.
    const double steering = 0.5 * column.steering_wheel_inertia * 20.0 * 20.0 +
                            0.5 * spec.steering.rack_mass * 0.4 * 0.4;
    fmt::print(
        "Model {} in torque mode, RK4: rack up to {:.2f} mm; energy error {:.3g} J at 2 ms, "
        "{:.3g} J at 1 ms (ratio {:.1f}); the steering's energy at least {:.3g} J\n",
        vehicleModelName(kind), 1e3 * fine.largest_rack, coarse.worst, fine.worst,
        coarse.worst / fine.worst, steering);
    EXPECT_GT(fine.largest_rack, spec.steering.rack_end_stop->gap) << "the stop was not reached";
    EXPECT_GT(coarse.worst / fine.worst, 8.0) << "Model " << vehicleModelName(kind);
    EXPECT_LT(fine.worst, 1e-2 * steering) << "Model " << vehicleModelName(kind);
  }
}

}  // namespace
}  // namespace steercal::dynamics

#pragma once
// Shared set-up of the vehicle-model tests: the reference car, its maneuvers, Model 4
// functions fitted from a small sweep, and channel error measures.

#include <cmath>
#include <string>
#include <vector>

#include "reference_car.hpp"
#include "steercal/dynamics/mbs/energy.hpp"
#include "steercal/dynamics/vehicle/simulation.hpp"
#include "steercal/fit/fit.hpp"
#include "steercal/kinematics/sweep.hpp"

namespace steercal::testing {

inline const std::string kManeuvers = STEERCAL_SOURCE_DIR "/data/maneuvers/";

inline dynamics::Maneuver referenceManeuver() {
  return dynamics::loadManeuverFile(kManeuvers + "step-steer-100kph.yaml");
}

/// RMS of a − b over the samples, and the peak |b|.
struct ChannelError {
  double rms = 0.0, peak = 0.0;
  double relative() const { return rms / peak; }
};
inline ChannelError channelError(const std::vector<double>& a, const std::vector<double>& b) {
  ChannelError e;
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    e.rms += (a[i] - b[i]) * (a[i] - b[i]);
    e.peak = std::max(e.peak, std::abs(b[i]));
  }
  e.rms = std::sqrt(e.rms / static_cast<double>(n));
  return e;
}

/// Mean of a channel over [t0, t1].
inline double meanOver(const dynamics::SimulationResult& r, const std::string& channel, double t0,
                       double t1) {
  const std::vector<double> t = r.column("t_s"), v = r.column(channel);
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= t0 && t[i] <= t1) {
      sum += v[i];
      ++count;
    }
  return sum / count;
}

/// Model 4's functions (road frame) fitted to a sweep of the car on `grid`.
inline std::array<std::shared_ptr<const dynamics::WheelSteeringFunctions>, 2> fittedSet(
    const VehicleSpec& spec, const SweepGrid& grid, fit::Form form, int degree_r = 1) {
  const SweepResult sweep = runSweep(spec, grid);
  std::array<std::shared_ptr<const dynamics::WheelSteeringFunctions>, 2> out;
  for (Side side : kBothSides) {
    auto f = std::make_shared<dynamics::WheelSteeringFunctions>();
    f->frame = fit::Frame::Road;
    for (fit::Target target : {fit::Target::Delta, fit::Target::Gamma}) {
      fit::FitOptions options;
      options.form = form;
      options.degrees.r = degree_r;
      const auto samples =
          fit::samplesFromSweep(sweep, side, target, fit::Frame::Road, form == fit::Form::Eq19);
      (target == fit::Target::Delta ? f->delta : f->gamma) =
          fit::fitSteeringFunction(samples, options).function;
    }
    out[sideIndex(side)] = f;
  }
  return out;
}

/// Model 4k's fitted quantities, in the order kinematicSamples gives them.
inline constexpr const char* kKinematicTargets[5] = {"delta", "gamma", "wc_x", "wc_y", "wc_z"};

/// The ok rows of one side of a zero-roll sweep as samples of Model 4k's functions of (z, r):
/// chassis-frame δ and γ, rad, and the wheel centre's x, y and z, m.
inline std::array<std::vector<fit::FitSample>, 5> kinematicSamples(const SweepResult& sweep,
                                                                   Side side) {
  std::array<std::vector<fit::FitSample>, 5> samples;
  const fit::Target targets[5] = {fit::Target::Delta, fit::Target::Gamma, fit::Target::WheelCentreX,
                                  fit::Target::WheelCentreY, fit::Target::WheelCentreZ};
  for (std::size_t k = 0; k < samples.size(); ++k)
    samples[k] = fit::samplesFromSweep(sweep, side, targets[k], fit::Frame::Chassis, true);
  return samples;
}

/// Model 4k's fits: cubic B-splines in (z, r) with the fit's default knots, one interval per
/// two sweep spacings on each axis (docs/fit.md).
inline fit::FitOptions kinematicFitOptions() {
  fit::FitOptions options;
  options.form = fit::Form::Spline;
  return options;
}

/// The sweep Model 4k's fits take, as the pipeline's: the car's whole rack travel in 41
/// values, ±80 mm of wheel travel in 21, no roll.
inline SweepGrid kinematicGrid(const VehicleSpec& spec) {
  const double travel = spec.steering.rack_travel;
  return {{-travel, travel, 41}, {-0.08, 0.08, 21}, {0.0, 0.0, 1}};
}

/// Model 4k's functions fitted to a zero-roll sweep of the car on `grid`.
inline std::array<std::shared_ptr<const dynamics::WheelSteeringFunctions>, 2> fittedKinematicSet(
    const VehicleSpec& spec, const SweepGrid& grid) {
  const SweepResult sweep = runSweep(spec, grid);
  std::array<std::shared_ptr<const dynamics::WheelSteeringFunctions>, 2> out;
  for (Side side : kBothSides) {
    const auto samples = kinematicSamples(sweep, side);
    std::array<fit::SteeringFunction, 5> fitted;
    for (std::size_t k = 0; k < samples.size(); ++k)
      fitted[k] = fit::fitSteeringFunction(samples[k], kinematicFitOptions()).function;
    auto f = std::make_shared<dynamics::WheelSteeringFunctions>();
    f->frame = fit::Frame::Chassis;
    f->delta = fitted[0];
    f->gamma = fitted[1];
    f->wheel_centre = std::array{fitted[2], fitted[3], fitted[4]};
    out[sideIndex(side)] = f;
  }
  return out;
}

/// Eq. 20 on a coarse sweep (±30 mm of rack, ±60 mm of wheel travel, ±0.08 rad of roll).
inline std::array<std::shared_ptr<const dynamics::WheelSteeringFunctions>, 2> fittedEq20(
    const VehicleSpec& spec, int degree_r = 1) {
  return fittedSet(spec, {{-0.03, 0.03, 13}, {-0.06, 0.06, 9}, {-0.08, 0.08, 5}}, fit::Form::Eq20,
                   degree_r);
}

/// The reference car's eq. 20 functions, fitted once per test program.
inline const std::array<std::shared_ptr<const dynamics::WheelSteeringFunctions>, 2>& eq20() {
  static const auto functions = fittedEq20(referenceCar());
  return functions;
}

/// The reference car's Model 4k functions over the full rack travel and ±80 mm of wheel
/// travel, fitted once per test program.
inline const std::array<std::shared_ptr<const dynamics::WheelSteeringFunctions>, 2>& kinematic() {
  static const auto functions = fittedKinematicSet(referenceCar(), kinematicGrid(referenceCar()));
  return functions;
}

/// The functions model `kind` reads: Model 4's eq. 20, Model 4k's path, none for the others.
inline const std::array<std::shared_ptr<const dynamics::WheelSteeringFunctions>, 2>& functionsOf(
    dynamics::VehicleModelKind kind) {
  return kind == dynamics::VehicleModelKind::Model4k ? kinematic() : eq20();
}

/// The reference car with the tyres' lateral forces, rolling resistance and every damper
/// off: conservative.
inline VehicleSpec conservativeCar() {
  VehicleSpec spec = referenceCar();
  spec.front.damper.damping = spec.rear.damper.damping = 0.0;
  for (TyreSpec* t : {&spec.tyres.front, &spec.tyres.rear}) {
    t->vertical_damping = t->rolling_resistance = 0.0;
    t->cornering_stiffness = t->camber_stiffness = 0.0;
  }
  return spec;
}

struct EnergyDrift {
  double worst = 0.0, initial = 0.0;  // J
  double largest_front_travel = 0.0;  // m, |travel| of the front left wheel
  double largest_rack = 0.0;          // m, |r|
};

/// A free motion of `v` from its static rest with independent speeds `qd` for 1 s under RK4
/// at `dt`, at zero time-dependent input (t = 0 throughout for the forces' inputs): the
/// largest change of the total energy.
inline EnergyDrift energyDrift(const VehicleSpec& spec, const dynamics::VehicleModel& v, double dt,
                               const Eigen::VectorXd& qd) {
  using namespace dynamics;
  const StaticEquilibrium rest = solveStaticEquilibrium(spec, v);
  const VehicleForces forces = makeVehicleForces(spec, v, rest.preloads);
  Embedding<double> system(v.model, v.independent);
  for (const auto& element : forces.elements) system.addForceElement(element);
  const std::array<double, kVehicleInputCount> at_rest{};  // C_r(V) at V = 0
  const IntegratorInputs inputs{at_rest, {}};
  auto energy = [&] {
    return kineticEnergy(v.model, system.bodies()) + gravitationalEnergy(v.model, system.bodies()) +
           system.potentialEnergy(0.0);
  };
  system.setCoordinates(rest.q);
  IntegrationState s{0.0, rest.q(v.independent), qd};
  IntegratorStatistics stats;
  StepWorkspace workspace;
  system.accelerations(s.q, s.qd, s.t, {at_rest, {}, {}});
  EnergyDrift out;
  out.initial = energy();
  for (int k = 0; k < static_cast<int>(std::lround(1.0 / dt)); ++k) {
    step(system, s, dt, FixedStepMethod::RungeKutta4, stats, workspace, inputs);
    system.accelerations(s.q, s.qd, s.t, {at_rest, {}, {}});
    out.worst = std::max(out.worst, std::abs(energy() - out.initial));
    const double travel =
        v.wheelHeight(Side::Left, system.coordinates()[v.coordinate(lcaAngle(Side::Left))]);
    out.largest_front_travel = std::max(out.largest_front_travel, std::abs(travel));
    out.largest_rack = std::max(
        out.largest_rack, std::abs(system.coordinates()[v.coordinate(VehicleCoordinate::Rack)]));
  }
  return out;
}

/// The demo's sweep (scripts/demo.sh): full rack travel, ±80 mm, ±6° of roll.
inline SweepGrid demoGrid() {
  return {{-0.0745, 0.0745, 41},
          {-0.08, 0.08, 21},
          {-6 * 0.017453292519943295, 6 * 0.017453292519943295, 11}};
}

}  // namespace steercal::testing

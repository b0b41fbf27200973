#pragma once
// Shared set-up of the vehicle-model tests: the reference car, its maneuvers, Model 4
// functions fitted from a small sweep, and channel error measures.

#include <cmath>
#include <string>
#include <vector>

#include "reference_car.hpp"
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

/// The demo's sweep (scripts/demo.sh): full rack travel, ±80 mm, ±6° of roll.
inline SweepGrid demoGrid() {
  return {{-0.0745, 0.0745, 41},
          {-0.08, 0.08, 21},
          {-6 * 0.017453292519943295, 6 * 0.017453292519943295, 11}};
}

}  // namespace steercal::testing

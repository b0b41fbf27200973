#pragma once
// Model 1 (docs/vehicle-models.md) built a second time in Simbody 3.7, the independent peer code of
// docs/validation.md (the paper validated against DADS). It does not include Simbody's headers, so
// any target can use it; the library itself is compiled without NDEBUG and as C++17, as
// Debian's Simbody needs.
//
// What it shares with our Model 1, and what it does not:
// - Shared on purpose: the vehicle file, the mass properties of each body (read from our
//   built Model's Body entries, so they match exactly), the static setup (our spring
//   preloads and our equilibrium pose), and the tyre law (tyreForces / tyreWrench).
// - Its own: the tree (Simbody mobilizers: Free chassis and rear axle with quaternions,
//   Pin arms, pinion and wheels, Slider rack, Ball knuckles), the loop closures (Ball at
//   UCA_U, Rod tie rods and rear links, a CoordinateCoupler r = c·θ for the rack and
//   pinion), the rack's prescribed Motion, and every joint, constraint and force
//   attachment point, taken from the vehicle file's hardpoints rather than from our
//   Model. Simbody's own O(n) formulation with Lagrange multipliers and projection
//   instead of our embedding.
// - The initial state is fitted, mobilizer by mobilizer, to the body poses and velocities of
//   our assembled initial state (the equilibrium at the maneuver's speed), then projected.
//   The constructor checks that the fit reproduces our poses and satisfies Simbody's
//   constraints, which it can only do if both trees describe the same mechanism.

#include <memory>

#include "steercal/dynamics/vehicle/simulation.hpp"

namespace steercal::dynamics {

class SimbodyModel1 {
 public:
  /// Builds the model and its initial state: our static equilibrium (solveStaticEquilibrium
  /// on our Model 1, rolling tyres) with the same initial speed and wheel spins as
  /// simulate(). Throws std::invalid_argument for a maneuver with speed hold (not modelled
  /// here), std::runtime_error when the fitted state does not match ours.
  SimbodyModel1(const VehicleSpec& spec, const Maneuver& maneuver);
  ~SimbodyModel1();
  SimbodyModel1(const SimbodyModel1&) = delete;
  SimbodyModel1& operator=(const SimbodyModel1&) = delete;

  /// The maneuver integrated by Simbody (RungeKuttaMersonIntegrator at the given accuracy,
  /// no interpolation, so every sample is a step end), sampled every output_interval, with
  /// the channels of simulate() (simulationChannels(), same definitions). The result's
  /// statistics count Simbody's steps, rejected steps and realizations (rhs_calls), and its
  /// equilibrium is ours.
  ///
  /// Where the rack input's velocity jumps (the ends of the reference maneuver's ramp),
  /// each integration stops and restarts, with the velocities made consistent with the
  /// input's new velocity as `kink` says. Our embedding keeps the independent speeds
  /// (chassis, LCAs, axle bounce and roll, spins) through such a jump and re-solves the
  /// dependent ones, which HoldIndependentSpeeds reproduces; SimbodyProjection is
  /// Simbody's own least-squares projection of all speeds, to see how much it matters.
  enum class RackKink { HoldIndependentSpeeds, SimbodyProjection };
  SimulationResult simulate(double accuracy, double output_interval,
                            RackKink kink = RackKink::HoldIndependentSpeeds);

  /// Median seconds of one full forward-dynamics evaluation (realize to
  /// Stage::Acceleration after invalidating the positions) at the initial state, over
  /// `repeats` calls.
  double secondsPerEvaluation(int repeats);

  /// How well the initial state fitted ours, before projection: the largest body-origin
  /// distance (m) and rotation difference (max-norm of R − R_ours) over all bodies, and the
  /// max-norms of Simbody's position and velocity constraint errors.
  struct FitReport {
    double position = 0.0, rotation = 0.0, constraint_position = 0.0, constraint_velocity = 0.0;
  };
  const FitReport& initialFit() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace steercal::dynamics

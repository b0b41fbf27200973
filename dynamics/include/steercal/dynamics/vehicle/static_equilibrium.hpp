#pragma once
// Static setup (docs/forces.md, as in Adams/Car): the spring preloads and the tyre deflections
// that hold the car at rest at design ride height under gravity. The suspension stays at its
// design position (LCA angles and the axle's bounce and roll zero relative to the chassis);
// the unknowns are the chassis height, roll and pitch and the four spring preloads, and the
// equations are zero generalized force on those seven independent coordinates.

#include <Eigen/Core>
#include <array>

#include "steercal/dynamics/vehicle/vehicle_forces.hpp"

namespace steercal::dynamics {

struct StaticEquilibrium {
  Eigen::VectorXd q;  // all coordinates, at rest
  SpringPreloads preloads;
  std::array<double, 4> wheel_load{}, tyre_deflection{};  // by WheelPosition, N and m
  int iterations = 0;
  double residual = 0.0;  // largest generalized force left, N or N·m
};

/// Throws std::runtime_error naming the residual when Newton does not converge.
StaticEquilibrium solveStaticEquilibrium(const VehicleSpec& spec, const VehicleModel& vehicle,
                                         LongitudinalMode mode = LongitudinalMode::Rolling);

/// The independent speeds of the car at rest in `rest` set rolling straight at `speed`, m/s:
/// the chassis's forward speed, and each wheel's spin at its loaded radius.
Eigen::VectorXd rollingSpeeds(const VehicleSpec& spec, const VehicleModel& vehicle,
                              const StaticEquilibrium& rest, double speed);

}  // namespace steercal::dynamics

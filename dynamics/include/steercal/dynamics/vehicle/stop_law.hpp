#pragma once
// The law of a bump or rebound stop (docs/forces.md), shared by the stops of our models and
// of the Simbody peer, as the tyre law is: the force of the vehicle file's table at the
// compression beyond the gap, plus damping that rises from nothing over the first millimetre
// of contact (as Adams's STEP on the penetration), so that a stop meets a wheel without a
// step in force. A stop only ever pushes.

#include <algorithm>
#include <optional>

#include "steercal/common/pchip.hpp"
#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::dynamics {

struct StopLaw {
  static constexpr double kDampingRamp = 1e-3;  // m
  PchipInterpolant table;
  double gap = 0.0, damping = 0.0;
  explicit StopLaw(const TravelStopSpec& spec)
      : table(spec.compression, spec.force), gap(spec.gap), damping(spec.damping) {}
  /// The force, N ≥ 0, at `travel` towards the stop (m from design), closing at `rate`.
  double force(double travel, double rate) const {
    const double compression = travel - gap;
    if (!(compression > 0.0)) return 0.0;
    double f = 0.0, slope = 0.0;
    table.evaluate(compression, f, slope);
    return std::max(0.0, f + damping * std::min(1.0, compression / kDampingRamp) * rate);
  }
  /// The energy it holds at `travel`, J.
  double energy(double travel) const { return travel > gap ? table.integral(travel - gap) : 0.0; }
};

/// A wheel's bump and rebound stops together, on its travel s (m, up from design).
struct WheelStopLaws {
  std::optional<StopLaw> bump, rebound;
  explicit WheelStopLaws(const SuspensionStopsSpec& spec) {
    if (spec.bump) bump.emplace(*spec.bump);
    if (spec.rebound) rebound.emplace(*spec.rebound);
  }
  /// The force on the wheel, N, up along the chassis's z axis (the chassis takes the
  /// opposite): up in rebound, down in bump, at travel s rising at `rate`.
  double upwardForce(double s, double rate) const {
    return (rebound ? rebound->force(-s, -rate) : 0.0) - (bump ? bump->force(s, rate) : 0.0);
  }
  double energy(double s) const {
    return (bump ? bump->energy(s) : 0.0) + (rebound ? rebound->energy(-s) : 0.0);
  }
};

}  // namespace steercal::dynamics

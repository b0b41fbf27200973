#pragma once
// A live run's steering (docs/realtime.md, "Timing"): the driver's input is sampled at the
// start of every step, and the steering moves on a straight line to it, reaching it at the
// step's end, so that the rack's driving constraint stays continuous. The samples travel in
// the evaluation's inputs u (VehicleInput's kLiveSteering*): the sample the step starts
// from, the one before it, and the one it ends on. They are read as a replay of the run's
// record reads its table (linearAt: a sample belongs to the line that ends there), so that
// the replay gives the same bits.

#include "steercal/common/linear_table.hpp"
#include "steercal/dynamics/mbs/evaluation_inputs.hpp"
#include "steercal/dynamics/vehicle/vehicle_model.hpp"

namespace steercal::dynamics {

/// The steering at t within the step, in the input's unit, and its rate. Before the first
/// step (no sample before the start) the start's value is held.
inline LinearSample liveSteeringAt(ValueView u, double t) {
  const double start_time = u[kLiveSteeringStartTime], start = u[kLiveSteeringStart];
  if (t > start_time)
    return linearBetween(start_time, start, u[kLiveSteeringEndTime], u[kLiveSteeringEnd], t);
  const double before_time = u[kLiveSteeringBeforeTime];
  if (!(before_time < start_time)) return {start, 0.0};
  return linearBetween(before_time, u[kLiveSteeringBefore], start_time, start, t);
}

}  // namespace steercal::dynamics

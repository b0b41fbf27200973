#pragma once
// A live run's steering (docs/realtime.md, "Timing"). The driver's input is sampled at the
// start of every step and joined to the samples before it by straight lines, which keep the
// rack's driving constraint continuous. The lines are read as a replay of the run's record
// reads its table (linearAt): a sample carries the slope of the line that starts there. So
// RK4's last stage, at the step's end, needs the line after it, and a sample reaches the car
// two steps after it was taken: the step from t_k to t_k+1 runs on the samples at t_k,
// t_k+1 and t_k+2, the last of them taken at t_k. They travel in the evaluation's inputs u
// (VehicleInput's kLiveSteering*), and the replay gives the same bits.

#include "steercal/common/linear_table.hpp"
#include "steercal/dynamics/mbs/evaluation_inputs.hpp"
#include "steercal/dynamics/vehicle/vehicle_model.hpp"

namespace steercal::dynamics {

/// The steering at t within the step, in the input's unit, and its rate. A run starts at
/// t = 0, where its first sample is held, as a table holds its first point before it.
inline LinearSample liveSteeringAt(ValueView u, double t) {
  const double t0 = u[kLiveSteeringTime0], t1 = u[kLiveSteeringTime1];
  const double v0 = u[kLiveSteering0], v1 = u[kLiveSteering1];
  if (!(t1 > t0) || (t <= t0 && t0 <= 0.0)) return {v0, 0.0};  // set-up, or the run's start
  if (t < t1) return linearFrom(t0, v0, t1, v1, t);
  return linearFrom(t1, v1, u[kLiveSteeringTime2], u[kLiveSteering2], t);
}

}  // namespace steercal::dynamics

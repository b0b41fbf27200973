// Drives a car for one second of simulated time with the installed steercal library, as a
// simulator's own loop would: one step() per millisecond, a steering input, and the state
// it gets back. Exits 1 with the library's message on any error.
//
//   drive_one_second VEHICLE.yaml MANEUVER.yaml

#include <cmath>
#include <cstdio>
#include <steercal/realtime/live_vehicle.hpp>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s VEHICLE.yaml MANEUVER.yaml\n", argv[0]);
    return 2;
  }
  try {
    steercal::realtime::LiveVehicle car(argv[1], argv[2], {});
    steercal::realtime::DriverControls controls;
    const long steps = std::lround(1.0 / car.stepSize());
    for (long k = 0; k < steps; ++k) {
      controls.steering = 0.5 * std::sin(2.0 * 3.141592653589793 * 1.0 * k * car.stepSize());
      const steercal::realtime::VehicleOutputs& out = car.step(controls);
      if (k % 250 == 249)
        std::printf(
            "t = %.3f s: x = %.3f m, y = %.3f m, yaw = %.4f rad, yaw rate %.4f rad/s, "
            "feedback %.3f N·m\n",
            out.time_s, out.position_m[0], out.position_m[1], out.yaw_rad,
            out.angular_rate_radps[2], out.steering_feedback_torque_nm);
    }
    const steercal::realtime::VehicleOutputs& end = car.outputs();
    // Rolling at about 80 km/h for a second: 22 m down the road.
    if (!(end.time_s > 0.999 && end.position_m[0] > 20.0 && end.position_m[0] < 25.0)) {
      std::fprintf(stderr, "unexpected state: t = %g s, x = %g m\n", end.time_s, end.position_m[0]);
      return 1;
    }
  } catch (const steercal::realtime::LiveVehicleError& e) {
    std::fprintf(stderr, "steercal: %s\n", e.what());
    return 1;
  }
  return 0;
}

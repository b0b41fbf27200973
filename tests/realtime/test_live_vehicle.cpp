// The library API of a live run (live_vehicle.hpp): a record of its applied inputs replays
// the run bit for bit through simulate(), a step allocates nothing, the inputs are limited as
// documented, and the outputs agree with the channels and with closed forms.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "live_maneuver.hpp"
#include "steercal/dynamics/vehicle/driver_inputs.hpp"
#include "steercal/dynamics/vehicle/linear_model.hpp"
#include "steercal/dynamics/vehicle/simulation.hpp"
#include "steercal/kinematics/vehicle_file.hpp"
#include "steercal/realtime/live_vehicle.hpp"

namespace steercal::realtime {
namespace {

using testing::kReference;

std::filesystem::path liveManeuver(double duration, const std::string& name,
                                   const std::string& input = "steering_wheel") {
  return testing::liveManeuver(std::filesystem::temp_directory_path(), duration, name, input);
}

/// A driver at 100 Hz in a 1 kHz loop: a steering sine (`amplitude` in the input's unit),
/// the throttle, then the brake.
DriverControls driverAt(long step, double amplitude) {
  const double t = 1e-3 * static_cast<double>(step - step % 10);
  DriverControls c;
  c.steering = amplitude * std::sin(2.0 * std::numbers::pi * 2.0 * t);
  c.throttle = step >= 50 && step < 150 ? 0.3 : 0.0;
  c.brake = step >= 200 ? 0.2 : 0.0;
  return c;
}

/// Drives 0.3 s live, records the applied inputs as `drive --record` does, replays them
/// through simulate() and counts the output values whose bits differ.
void expectReplayIsBitForBit(const std::string& input, dynamics::SteeringInput steering,
                             double amplitude) {
  const auto maneuver_file = liveManeuver(0.3, "live_replay_" + input, input);
  LiveVehicle car(kReference, maneuver_file, {});
  const std::size_t n = LiveVehicle::channelNames().size();
  std::vector<std::vector<double>> live(1, std::vector<double>(n));
  car.channels(live[0].data());
  const dynamics::RecordedColumns columns{steering, true, true};
  std::string record = dynamics::driverInputsHeader(columns);
  const auto write = [&](const AppliedControls& a) {
    record +=
        dynamics::driverInputsRow(columns, {a.time_s, a.steering, a.throttle, a.brake, a.gear});
  };
  for (long k = 0; k < 300; ++k) {
    car.step(driverAt(k, amplitude));
    write(car.applied());
    live.emplace_back(n);
    car.channels(live.back().data());
  }
  write(car.appliedNow());
  write(car.appliedAhead());

  const VehicleSpec spec = loadVehicleFile(kReference);
  const dynamics::Maneuver replay =
      dynamics::withDriverInputs(dynamics::loadManeuverFile(maneuver_file),
                                 dynamics::parseDriverInputs(record, "record", steering));
  dynamics::SimulationOptions options;
  options.longitudinal = dynamics::LongitudinalMode::Slip;
  const dynamics::SimulationResult result =
      dynamics::simulate(spec, dynamics::VehicleModelKind::Model1, replay, options);
  ASSERT_EQ(result.rows.size(), live.size());
  long differing = 0;
  for (std::size_t r = 0; r < live.size(); ++r)
    for (std::size_t c = 0; c < n; ++c)
      if (std::bit_cast<std::uint64_t>(live[r][c]) !=
              std::bit_cast<std::uint64_t>(result.rows[r][c]) &&
          differing++ < 5)
        ADD_FAILURE() << "row " << r << " (t = " << live[r][0] << " s), " << result.columns[c]
                      << ": live " << live[r][c] << ", replay " << result.rows[r][c];
  EXPECT_EQ(differing, 0) << "of " << live.size() * n << " values";
  // It steered, drove and braked.
  const auto column = [&](const char* name) {
    const auto names = LiveVehicle::channelNames();
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  EXPECT_GT(std::abs(live[130][column("ay_mps2")]), 0.05);
  EXPECT_GT(live[120][column("drive_torque_fl_nm")], 10.0);
  EXPECT_LT(live[290][column("ax_mps2")], -1.0);
}

TEST(LiveVehicle, ItsRecordReplaysBitForBitThroughSimulateInAngleMode) {
  expectReplayIsBitForBit("steering_wheel", dynamics::SteeringInput::SteeringWheel, 0.4);
}

TEST(LiveVehicle, ItsRecordReplaysBitForBitThroughSimulateInTorqueMode) {
  expectReplayIsBitForBit("steering_wheel_torque", dynamics::SteeringInput::SteeringWheelTorque,
                          3.0);
}

TEST(LiveVehicle, LimitsTheSteeringToTheRackAndRefusesWhatIsNotANumber) {
  LiveVehicle car(kReference, liveManeuver(1.0, "live_limits"), {});
  const VehicleSpec spec = loadVehicleFile(kReference);
  const double limit = spec.steering.rack_travel / spec.steering.rack_pinion_gain;
  EXPECT_DOUBLE_EQ(car.steeringLimit(), limit);
  DriverControls c;
  c.steering = 10.0 * limit;
  c.throttle = 1.5;
  car.step(c);
  car.step(c);
  car.step(c);
  EXPECT_EQ(car.applied().steering, limit) << "a sample reaches the car two steps on";
  EXPECT_EQ(car.applied().throttle, 1.0);
  const VehicleOutputs before = car.outputs();
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    c.steering = bad;
    EXPECT_THROW(car.step(c), LiveVehicleError);
  }
  c.steering = 0.0;
  c.gear = 9;
  try {
    car.step(c);
    ADD_FAILURE() << "gear 9 accepted";
  } catch (const LiveVehicleError& e) {
    EXPECT_NE(std::string(e.what()).find("gear 9"), std::string::npos) << e.what();
  }
  EXPECT_EQ(car.outputs().time_s, before.time_s) << "a refused step leaves the state";
  c.gear = kGearAutomatic;
  car.step(c);
  EXPECT_GT(car.outputs().time_s, before.time_s);
}

TEST(LiveVehicle, OutputsAgreeWithTheChannelsAndWithGravityAtTheStart) {
  LiveVehicleOptions options;
  const VehicleSpec spec = loadVehicleFile(kReference);
  LiveVehicle car(kReference, liveManeuver(1.0, "live_outputs"), options);
  const VehicleOutputs& start = car.outputs();
  // In its static equilibrium, rolling straight at 80 km/h: an accelerometer reads +g.
  EXPECT_NEAR(start.cueing_specific_force_mps2[2], 9.80665, 1e-3);
  EXPECT_NEAR(start.velocity_mps[0], 80.0 / 3.6, 1e-4);
  EXPECT_NEAR(start.wheels[0].centre_m[1], -start.wheels[1].centre_m[1], 1e-9) << "symmetry";
  EXPECT_NEAR(start.wheels[0].spin_rate_radps, start.wheels[1].spin_rate_radps, 1e-9);
  // Steer for half a second; then the outputs and the channels describe one state.
  DriverControls c;
  c.steering = 0.5;
  for (int k = 0; k < 500; ++k) car.step(c);
  const VehicleOutputs& out = car.outputs();
  const std::vector<std::string> names = LiveVehicle::channelNames();
  std::vector<double> channels(names.size());
  car.channels(channels.data());
  const auto channel = [&](const char* name) {
    return channels[static_cast<std::size_t>(std::find(names.begin(), names.end(), name) -
                                             names.begin())];
  };
  EXPECT_EQ(out.time_s, channel("t_s"));
  EXPECT_EQ(out.rack_m, channel("rack_m"));
  EXPECT_EQ(out.steering_feedback_torque_nm, channel("steering_wheel_torque_nm"));
  EXPECT_EQ(out.wheels[3].fz_n, channel("fz_rr_n"));
  EXPECT_NEAR(out.angular_rate_radps[2], channel("yaw_rate_radps"), 1e-12);
  // With the reference geometry +r steers right (docs/conventions.md): a right turn.
  EXPECT_LT(out.angular_rate_radps[2], -0.05);
  EXPECT_LT(out.yaw_rad, 0.0);
  // Wheel centres are where the chassis carries them: the front ones a wheelbase ahead of
  // the rear ones, whatever the heading.
  const auto& fl = out.wheels[0].centre_m;
  const auto& rl = out.wheels[2].centre_m;
  const dynamics::LinearModelParameters p = dynamics::linearModelParameters(spec);
  EXPECT_NEAR(std::hypot(fl[0] - rl[0], fl[1] - rl[1]), p.front_distance + p.rear_distance, 0.02);
}

}  // namespace
}  // namespace steercal::realtime

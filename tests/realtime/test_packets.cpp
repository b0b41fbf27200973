// The loop's parts, one by one: the packets' layouts and rules, the UDP input's latest-wins,
// drop and timeout logic (on a clock the test sets), the joystick mapping's reader, the
// address parser and the timing histogram.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <numbers>
#include <set>
#include <thread>

#include "../apps/command_run.hpp"
#include "steercal/realtime/fixed_rate_loop.hpp"
#include "steercal/realtime/joystick_mapping.hpp"
#include "steercal/realtime/packets.hpp"
#include "steercal/realtime/udp_input.hpp"

namespace steercal::realtime {
namespace {

InputPacket samplePacket() {
  InputPacket p;
  p.steering_kind = SteeringKind::Angle;
  p.gear = 3;
  p.sequence = 0x0102030405060708;
  p.sender_time_ns = 42;
  p.steering = -0.25;
  p.throttle = 0.5;
  p.brake = 0.125;
  return p;
}

TEST(InputPacket, IsLittleEndianAtItsDocumentedOffsetsAndRoundTrips) {
  const auto bytes = encodeInputPacket(samplePacket());
  EXPECT_EQ(std::string(bytes.begin(), bytes.begin() + 4), "SCIN");
  EXPECT_EQ(bytes[4], 1);
  EXPECT_EQ(bytes[5], 0);
  EXPECT_EQ(bytes[7], 3);
  EXPECT_EQ(bytes[8], 0x08);
  EXPECT_EQ(bytes[15], 0x01);
  double steering = 0.0;
  std::memcpy(&steering, &bytes[24], 8);  // this machine is little-endian too
  EXPECT_EQ(steering, -0.25);
  const DecodedInput d = decodeInputPacket(bytes);
  ASSERT_TRUE(d.packet) << d.problem;
  EXPECT_EQ(d.packet->sequence, 0x0102030405060708u);
  EXPECT_EQ(d.packet->gear, 3);
  EXPECT_EQ(d.packet->steering, -0.25);
  EXPECT_EQ(d.packet->brake, 0.125);
}

TEST(InputPacket, RefusesEachBrokenRuleWithItsReason) {
  const auto good = encodeInputPacket(samplePacket());
  const auto refused = [](std::span<const std::uint8_t> bytes) {
    return decodeInputPacket(bytes).problem;
  };
  EXPECT_EQ(refused(std::span(good).first(47)), "47 bytes; an input packet has 48");
  auto b = good;
  b[0] = 'X';
  EXPECT_NE(refused(b).find("magic"), std::string::npos);
  b = good;
  b[4] = 2;
  EXPECT_EQ(refused(b), "version 2; this build reads version 1");
  b = good;
  b[6] = 7;
  EXPECT_NE(refused(b).find("steering kind 7"), std::string::npos);
  for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    InputPacket p = samplePacket();
    p.steering = bad;
    EXPECT_EQ(refused(encodeInputPacket(p)), "a value that is not a finite number");
  }
  InputPacket p = samplePacket();
  p.brake = -0.1;
  EXPECT_NE(refused(encodeInputPacket(p)).find("within 0–1"), std::string::npos);
  p = samplePacket();
  p.gear = -5;
  EXPECT_NE(refused(encodeInputPacket(p)).find("gear -5"), std::string::npos);
}

TEST(OutputPacket, CarriesEveryFieldInTheDocumentedOrder) {
  VehicleOutputs out;
  out.time_s = 1.5;
  out.position_m = {10.0, -2.0, 0.3};
  out.yaw_rad = 0.25;
  out.wheels[3].fz_n = 4000.0;
  out.gear = -1;
  std::array<std::uint8_t, kOutputPacketSize> packet{};
  encodeOutputPacket(7, out, packet);
  EXPECT_EQ(std::string(packet.begin(), packet.begin() + 4), "SOUT");
  EXPECT_EQ(packet[6] + 256 * packet[7], static_cast<int>(kOutputFieldCount));
  EXPECT_EQ(packet[8], 7);
  const auto field = [&](const std::string& name) {
    const auto& fields = outputPacketFields();
    for (std::size_t k = 0; k < fields.size(); ++k)
      if (fields[k].name == name) {
        double v = 0.0;
        std::memcpy(&v, &packet[kOutputPacketHeaderSize + 8 * k], 8);
        return v;
      }
    throw std::out_of_range(name);
  };
  EXPECT_EQ(field("time"), 1.5);
  EXPECT_EQ(field("y"), -2.0);
  EXPECT_EQ(field("yaw"), 0.25);
  EXPECT_EQ(field("wheel_rr_fz"), 4000.0);
  EXPECT_EQ(field("gear"), -1.0);
  // Every name once.
  std::set<std::string> names;
  for (const OutputField& f : outputPacketFields()) names.insert(f.name);
  EXPECT_EQ(names.size(), kOutputFieldCount);
}

TEST(OutputPacket, DriveListsItsFieldsAndTheDocsShowThatTable) {
  const cli::testing::CommandRun r = cli::testing::run({"drive", "--list-packet-fields"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, outputPacketMarkdown());
  std::ifstream in(std::string(STEERCAL_SOURCE_DIR) + "/docs/realtime.md");
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(doc.find(outputPacketMarkdown()), std::string::npos)
      << "docs/realtime.md must hold `steercal drive --list-packet-fields`'s table";
}

/// A UDP input on a free port, and a socket that sends to it.
struct Loopback {
  UdpInput input{{"127.0.0.1", 0}, SteeringKind::Angle, 0.1, 5};
  UdpSocket sender = UdpSocket::connected({"127.0.0.1", input.port()});
  void send(std::uint64_t sequence, double steering, int gear = kGearAutomatic) {
    InputPacket p;
    p.sequence = sequence;
    p.steering = steering;
    p.gear = gear;
    p.throttle = 0.5;
    sender.send(encodeInputPacket(p));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));  // on the loopback, delivered
  }
};

constexpr std::int64_t kMs = 1'000'000;

TEST(UdpInput, TheLatestPacketWinsAndLateOrRepeatedOnesAreDropped) {
  Loopback l;
  DriverControls c = l.input.sample(0.0, 0, 0);
  EXPECT_TRUE(l.input.safeState()) << "before any packet";
  EXPECT_EQ(c.brake, kSafeStateBrake);
  l.send(5, 0.1);
  l.send(7, 0.3);
  l.send(6, 0.2);  // late
  l.send(7, 0.4);  // repeated
  c = l.input.sample(0.0, 10 * kMs, 0);
  EXPECT_FALSE(l.input.safeState());
  EXPECT_EQ(c.steering, 0.3);
  EXPECT_EQ(c.throttle, 0.5);
  EXPECT_EQ(l.input.counters().accepted, 2);
  EXPECT_EQ(l.input.counters().dropped, 2);
}

TEST(UdpInput, SilenceBeyondTheTimeoutIsTheSafeStateAndARestartedSenderIsHeard) {
  Loopback l;
  l.send(100, 0.2);
  EXPECT_FALSE((l.input.sample(0.0, 0, 0), l.input.safeState()));
  DriverControls c = l.input.sample(0.0, 100 * kMs, 0);  // at the timeout: still live
  EXPECT_FALSE(l.input.safeState());
  c = l.input.sample(0.0, 101 * kMs, 0);
  EXPECT_TRUE(l.input.safeState());
  EXPECT_EQ(c.throttle, 0.0);
  EXPECT_EQ(c.brake, kSafeStateBrake);
  EXPECT_EQ(c.steering, 0.2) << "held";
  EXPECT_EQ(l.input.counters().timeouts, 1);
  l.send(1, -0.1);  // the sender restarted its sequence
  c = l.input.sample(0.0, 150 * kMs, 0);
  EXPECT_FALSE(l.input.safeState());
  EXPECT_EQ(c.steering, -0.1);
}

TEST(UdpInput, ASenderThatRestartsFromZeroIsHeardAtOnce) {
  Loopback l;
  l.send(500, 0.2);
  l.input.sample(0.0, 0, 0);
  l.send(0, -0.3);  // restarted
  const DriverControls c = l.input.sample(0.0, 10 * kMs, 0);
  EXPECT_FALSE(l.input.safeState());
  EXPECT_EQ(c.steering, -0.3);
  EXPECT_EQ(l.input.counters().dropped, 0);
}

TEST(UdpInput, AGearTheGearboxLacksIsMalformedNotTheEndOfTheRun) {
  Loopback l;  // a five-speed box
  l.send(1, 0.1, 5);
  l.send(2, 0.2, 6);
  const DriverControls c = l.input.sample(0.0, 1 * kMs, 0);
  EXPECT_EQ(c.gear, 5);
  EXPECT_EQ(c.steering, 0.1);
  EXPECT_EQ(l.input.counters().malformed, 1);
  EXPECT_EQ(l.input.lastProblem(), "gear 6; the gearbox has 5 forward gears");
}

TEST(UdpInput, AMalformedPacketIsCountedAndNeverTrusted) {
  Loopback l;
  l.send(1, 0.2);
  InputPacket torque;
  torque.sequence = 2;
  torque.steering_kind = SteeringKind::Torque;
  torque.steering = 5.0;
  l.sender.send(encodeInputPacket(torque));
  const std::array<std::uint8_t, 3> junk{1, 2, 3};
  l.sender.send(junk);
  std::vector<std::uint8_t> huge(9000, 0);
  l.sender.send(huge);
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const DriverControls c = l.input.sample(0.0, 1 * kMs, 0);
  EXPECT_EQ(c.steering, 0.2);
  EXPECT_EQ(l.input.counters().malformed, 3);
  EXPECT_EQ(l.input.lastProblem(), "9000 bytes; an input packet has 48");
}

TEST(UdpEndpoint, NamesTheOptionAndTheRule) {
  EXPECT_EQ(UdpEndpoint::parse("127.0.0.1:9870", "--send").port, 9870);
  EXPECT_EQ(UdpEndpoint::parse("localhost:1", "--send").address, "localhost");
  for (const char* bad : {"127.0.0.1", "127.0.0.1:70000", "127.0.0.1:x", "300.1.1.1:80", ":80"}) {
    try {
      UdpEndpoint::parse(bad, "--input udp");
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--input udp '") + bad), std::string::npos)
          << e.what();
    }
  }
}

TEST(JoystickMapping, ReadsAWheelAndReportsEveryProblemAtItsLine) {
  const JoystickMapping m = parseJoystickMapping(
      "schema: steercal.joystick/1\n"
      "steering: {axis: 0, full_scale_deg: 450, invert: true}\n"
      "throttle: {axis: 2, released: 1, pressed: -1}\n"
      "gear_up: {button: 5}\n"
      "gear_down: {button: 4}\n",
      "wheel.yaml");
  EXPECT_NEAR(*m.steering.full_scale_angle, 450.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_TRUE(m.steering.invert);
  EXPECT_EQ(m.throttle->travel(1.0), 0.0);
  EXPECT_EQ(m.throttle->travel(-1.0), 1.0);
  EXPECT_EQ(m.throttle->travel(0.0), 0.5);
  EXPECT_EQ(*m.gear_up, 5);
  EXPECT_FALSE(m.brake);
  try {
    parseJoystickMapping(
        "schema: steercal.joystick/1\n"
        "steering: {axis: -1, full_scale_deg: 450, full_scale_nm: 3}\n"
        "brake: {axis: 1, released: 0.5, pressed: 0.5}\n"
        "gear_up: {button: 5}\n"
        "force_feedback: {gain: 20}\n"
        "clutch: {axis: 3}\n",
        "bad.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const JoystickMappingError& e) {
    const std::string text = e.what();
    for (const char* expected : {"bad.yaml:2", "steering.axis", "exactly one of full_scale_deg",
                                 "bad.yaml:3", "brake.pressed", "gear_up",
                                 "both gear_up and gear_down", "force_feedback.gain", "clutch"})
      EXPECT_NE(text.find(expected), std::string::npos) << expected << " in\n" << text;
  }
}

TEST(JoystickMapping, OneBadValueIsOneProblem) {
  for (const char* text :
       {"schema: steercal.joystick/1\nsteering: {axis: 0, full_scale_deg: .inf}\n",
        "schema: steercal.joystick/1\nsteering: {axis: 0, full_scale_nm: 2}\n"
        "brake: {axis: 1, released: .nan, pressed: -1}\n"}) {
    try {
      parseJoystickMapping(text, "one.yaml");
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const JoystickMappingError& e) {
      EXPECT_EQ(e.problems().size(), 1u) << e.what();
    }
  }
}

TEST(TimeHistogram, QuantilesOfKnownDurations) {
  TimeHistogram h;
  for (int k = 1; k <= 1000; ++k) h.add(1000 * k);  // 1 µs … 1 ms
  EXPECT_EQ(h.count(), 1000);
  EXPECT_EQ(h.max(), 1e6);
  EXPECT_NEAR(h.quantile(0.5), 500e3, 100.0);  // within a bin
  EXPECT_NEAR(h.quantile(0.99), 990e3, 100.0);
  EXPECT_EQ(h.quantile(1.0), 1e6);
  h.add(3'000'000'000);  // beyond the bins: the maximum stays exact
  EXPECT_EQ(h.max(), 3e9);
  EXPECT_EQ(h.quantile(1.0), 3e9);
}

}  // namespace
}  // namespace steercal::realtime

namespace steercal::realtime {
namespace {

// A step that works past its period is an overrun and a missed deadline; one that waits
// past it (the machine's doing, as a preemption) is a missed deadline only. Either way the
// loop takes every step and keeps to its absolute deadlines.
TEST(FixedRateLoop, TellsTheModelsOverrunsFromTheMachinesDelays) {
  const std::atomic<bool> stop{false};
  LoopOptions options;
  options.rate_hz = 1000.0;
  options.max_steps = 40;
  LoopStatistics s;
  long statuses = 0;
  const std::int64_t start = monotonicNow();
  runFixedRate(
      options, stop, s,
      [](long k) {
        if (k == 10) {  // 3 ms of work
          const std::int64_t from = threadCpuNow();
          while (threadCpuNow() - from < 3'000'000) {
          }
        }
        if (k == 25) std::this_thread::sleep_for(std::chrono::milliseconds(3));  // 3 ms waiting
        return true;
      },
      [&](const LoopStatistics&, double) { ++statuses; });
  EXPECT_EQ(s.steps, 40);
  EXPECT_EQ(s.overruns, 1);
  EXPECT_GE(s.missed_deadlines, 2);
  EXPECT_GE(s.compute_cpu.max(), 3e6);
  EXPECT_GE(s.compute.max(), 3e6);
  // 40 periods of 1 ms end no earlier than 40 ms after the start.
  EXPECT_GE(monotonicNow() - start, 40'000'000);
  EXPECT_EQ(statuses, 0) << "the status interval, 1 s, is longer than the run";
}

}  // namespace
}  // namespace steercal::realtime

namespace steercal::realtime {
namespace {

// A stall longer than the largest lag (0.1 s) is not followed by a burst of steps faster
// than real time: the schedule restarts from the step after it.
TEST(FixedRateLoop, RestartsItsScheduleAfterAStallRatherThanRaceToCatchUp) {
  const std::atomic<bool> stop{false};
  LoopOptions options;
  options.rate_hz = 1000.0;
  options.max_steps = 60;
  LoopStatistics s;
  const std::int64_t start = monotonicNow();
  runFixedRate(
      options, stop, s,
      [](long k) {
        if (k == 10) std::this_thread::sleep_for(std::chrono::milliseconds(250));
        return true;
      },
      [](const LoopStatistics&, double) {});
  const double wall = 1e-9 * static_cast<double>(monotonicNow() - start);
  EXPECT_GE(s.resyncs, 1);  // a loaded machine may stall again
  EXPECT_GT(s.skipped_s, 0.14);
  // 11 periods, the stall, then 49 periods kept to the clock again: racing to catch up
  // would run them at once, ending at about 0.26 s, each of them a missed deadline.
  EXPECT_GE(wall, 0.250 + 0.049);
  EXPECT_LT(s.missed_deadlines, 40);
}

}  // namespace
}  // namespace steercal::realtime

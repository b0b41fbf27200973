// `steercal drive` end to end on 127.0.0.1 (docs/realtime.md): the loop at 1 kHz with a
// client sending steering at 100 Hz, its output packets and their sequence, the summary, the
// record replayed bit for bit by `simulate --inputs`, malformed packets, the input timeout's
// safe state, SIGTERM, and a virtual steering wheel through SDL. Traffic stays on the
// loopback, bounded in count and time.

#include <SDL2/SDL.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <sstream>
#include <thread>

#include "../apps/command_run.hpp"
#include "drive_process.hpp"
#include "live_maneuver.hpp"
#include "steercal/realtime/input_source.hpp"
#include "steercal/realtime/packets.hpp"

namespace steercal::realtime {
namespace {

using namespace std::chrono_literals;
using testing::ChildProcess;
using testing::kReference;

const std::string kSteercal = std::string(STEERCAL_BINARY_DIR) + "/apps/steercal";

std::filesystem::path freshDirectory(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("steercal_drive_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t column(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::out_of_range("no column " + name);
    return static_cast<std::size_t>(it - header.begin());
  }
  double at(std::size_t row, const std::string& name) const {
    return std::stod(rows[row][column(name)]);
  }
};

Csv readCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  Csv csv;
  std::string line;
  const auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::stringstream s(l);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    return cells;
  };
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line)) csv.rows.push_back(split(line));
  return csv;
}

nlohmann::json readJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The state packets drive sends, received as they come.
struct Receiver {
  UdpSocket socket = UdpSocket::bound({"127.0.0.1", 0});
  std::vector<std::vector<std::uint8_t>> packets;
  void drain() {
    std::vector<std::uint8_t> buffer(2048);
    for (long n; (n = socket.receive(buffer)) >= 0;)
      packets.emplace_back(buffer.begin(), buffer.begin() + std::min<long>(n, 2048));
  }
  /// Waits (bounded) for the first packet: the loop is running and listening.
  bool awaitFirst(ChildProcess& child, std::chrono::seconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (packets.empty() && std::chrono::steady_clock::now() < end && !child.poll()) {
      drain();
      std::this_thread::sleep_for(1ms);
    }
    return !packets.empty();
  }
};

std::uint64_t get64(const std::vector<std::uint8_t>& p, std::size_t at) {
  std::uint64_t v = 0;
  for (int b = 0; b < 8; ++b) v |= static_cast<std::uint64_t>(p[at + b]) << (8 * b);
  return v;
}

std::vector<std::string> driveArgs(const std::filesystem::path& maneuver, std::uint16_t in_port,
                                   std::uint16_t out_port, const std::string& extra_rate = "100") {
  return {kSteercal,     "drive",
          "--vehicle",   kReference.string(),
          "--maneuver",  maneuver.string(),
          "--model",     "1",
          "--input",     "udp:127.0.0.1:" + std::to_string(in_port),
          "--send",      "udp:127.0.0.1:" + std::to_string(out_port),
          "--send-rate", extra_rate,
          "--record",    "run.csv",
          "--summary",   "summary.json"};
}

InputPacket steeringPacket(std::uint64_t sequence, double t) {
  InputPacket p;
  p.sequence = sequence;
  p.sender_time_ns = static_cast<std::uint64_t>(t * 1e9);
  p.steering = 0.3 * std::sin(2.0 * std::numbers::pi * 0.5 * t);
  p.throttle = 0.2;
  return p;
}

TEST(Drive, LoopbackAt1kHzWithAClientAt100HzAndItsRecordReplaysBitForBit) {
  const auto dir = freshDirectory("loopback");
  const auto maneuver = testing::liveManeuver(dir, 5.0, "live5");
  Receiver rx;
  const std::uint16_t in_port = testing::freeUdpPort();
  auto args = driveArgs(maneuver, in_port, rx.socket.localPort());
  args.insert(args.end(), {"--input-timeout", "0.5"});
  ChildProcess drive(args, dir);
  ASSERT_TRUE(drive.started());
  ASSERT_TRUE(rx.awaitFirst(drive, 60s)) << readText(dir / "err.txt");
  UdpSocket tx = UdpSocket::connected({"127.0.0.1", in_port});
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t sent = 0;
  // 100 Hz until drive ends (about 5 s), and never more than 15 s.
  while (!drive.poll() && std::chrono::steady_clock::now() - start < 15s) {
    const double t =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    tx.send(encodeInputPacket(steeringPacket(sent++, t)));
    rx.drain();
    std::this_thread::sleep_until(start + std::chrono::milliseconds(10 * sent));
  }
  ASSERT_EQ(drive.wait(10s), 0) << readText(dir / "err.txt");
  rx.drain();
  const nlohmann::json summary = readJson(dir / "summary.json");
  EXPECT_EQ(summary["steps"], 5000);
  EXPECT_EQ(summary["ended_by"], "duration");
  EXPECT_EQ(summary["outputs"]["packets"], 500);
  EXPECT_GT(summary["inputs"]["accepted"].get<long>(), 400) << summary.dump();
  EXPECT_EQ(summary["inputs"]["malformed"], 0);
  // Every output packet, in order: 500 at 100 Hz over 5000 steps.
  ASSERT_EQ(rx.packets.size(), 500u);
  for (std::size_t k = 0; k < rx.packets.size(); ++k) {
    const auto& p = rx.packets[k];
    ASSERT_EQ(p.size(), kOutputPacketSize);
    EXPECT_EQ(get64(p, 8), k) << "sequence";
    const double t = std::bit_cast<double>(get64(p, kOutputPacketHeaderSize));
    EXPECT_NEAR(t, 0.01 * static_cast<double>(k + 1), 1e-9) << "the time field";
  }
  // The record: a row per step, one at the end and the last sample's, steered as the client
  // said.
  const Csv run = readCsv(dir / "run.csv");
  ASSERT_EQ(run.rows.size(), 5002u);
  EXPECT_GT(std::abs(run.at(2600, "steering_wheel_angle_rad")), 0.05);
  // `simulate --inputs` replays it: the same inputs, bit for bit, and the same outputs.
  const int replay =
      ChildProcess({kSteercal, "simulate", "--vehicle", kReference.string(), "--maneuver",
                    maneuver.string(), "--model", "1", "--longitudinal", "slip", "--inputs",
                    "run.csv", "--record-inputs", "replay_inputs.csv", "--out", "replay.csv"},
                   dir)
          .wait(120s);
  ASSERT_EQ(replay, 0) << readText(dir / "err.txt");
  const Csv inputs = readCsv(dir / "replay_inputs.csv");
  const Csv outputs = readCsv(dir / "replay.csv");
  ASSERT_EQ(inputs.rows.size(), run.rows.size() - 1) << "all but the sample beyond the run";
  ASSERT_EQ(outputs.rows.size(), run.rows.size() - 1);
  long differing = 0;
  for (std::size_t r = 0; r < inputs.rows.size(); ++r) {
    for (std::size_t c = 0; c < inputs.header.size(); ++c)
      if (inputs.rows[r][c] != run.rows[r][run.column(inputs.header[c])] && differing++ < 5)
        ADD_FAILURE() << "row " << r << ", " << inputs.header[c] << ": replay "
                      << inputs.rows[r][c];
    // The replay's CSV has 10 significant digits; the record's 17 print to them exactly.
    for (std::size_t c = 0; c < outputs.header.size(); ++c) {
      const std::string& name = outputs.header[c];
      // The record's input columns hold the inputs, not the channels of those names (the
      // pedals and gear as the last evaluation saw them).
      if (std::find(inputs.header.begin(), inputs.header.end(), name) != inputs.header.end())
        continue;
      if (fmt::format("{:.10g}", run.at(r, name)) != outputs.rows[r][c] && differing++ < 5)
        ADD_FAILURE() << "row " << r << ", " << name << ": record " << run.at(r, name)
                      << ", replay " << outputs.rows[r][c];
    }
  }
  EXPECT_EQ(differing, 0);
}

TEST(Drive, MalformedPacketsAreCountedAndChangeNothing) {
  const auto dir = freshDirectory("malformed");
  Receiver rx;
  const std::uint16_t in_port = testing::freeUdpPort();
  ChildProcess drive(
      driveArgs(testing::liveManeuver(dir, 1.5, "live"), in_port, rx.socket.localPort()), dir);
  ASSERT_TRUE(rx.awaitFirst(drive, 60s)) << readText(dir / "err.txt");
  UdpSocket tx = UdpSocket::connected({"127.0.0.1", in_port});
  std::mt19937 random(7);
  const auto good = encodeInputPacket(steeringPacket(1, 0.5));
  const auto corrupt = [&](auto bytes, std::size_t at, std::uint8_t value) {
    bytes[at] = value;
    return bytes;
  };
  auto nan = steeringPacket(2, 0.5);
  nan.steering = std::nan("");
  auto pedal = steeringPacket(3, 0.5);
  pedal.throttle = 2.0;
  auto torque = steeringPacket(4, 0.5);
  torque.steering_kind = SteeringKind::Torque;
  int sent = 0;
  for (int k = 0; k < 40; ++k) {
    std::vector<std::uint8_t> noise(random() % 100);
    for (auto& b : noise) b = static_cast<std::uint8_t>(random());
    const std::vector<std::vector<std::uint8_t>> bad{
        noise,
        {good.begin(), good.begin() + static_cast<long>(random() % kInputPacketSize)},  // cut
        [&] {
          std::vector<std::uint8_t> longer(good.begin(), good.end());
          longer.push_back(0);
          return longer;
        }(),
        [&] {
          const auto b = corrupt(good, 0, 0x00);  // magic
          return std::vector<std::uint8_t>(b.begin(), b.end());
        }(),
        [&] {
          const auto b = corrupt(good, 4, 0x02);  // version
          return std::vector<std::uint8_t>(b.begin(), b.end());
        }(),
        [&] {
          const auto b = encodeInputPacket(k % 3 == 0 ? nan : k % 3 == 1 ? pedal : torque);
          return std::vector<std::uint8_t>(b.begin(), b.end());
        }()};
    for (const auto& packet : bad) {
      if (tx.send(packet)) ++sent;
    }
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(drive.wait(30s), 0) << readText(dir / "err.txt");
  const nlohmann::json summary = readJson(dir / "summary.json");
  EXPECT_EQ(summary["inputs"]["malformed"], sent) << summary.dump();
  EXPECT_EQ(summary["inputs"]["received"], sent);
  EXPECT_EQ(summary["inputs"]["accepted"], 0);
  // With nothing taken, every step applied the safe state.
  const Csv run = readCsv(dir / "run.csv");
  ASSERT_EQ(run.rows.size(), 1502u);
  for (std::size_t r = 0; r < run.rows.size(); ++r) {
    ASSERT_EQ(run.at(r, "steering_wheel_angle_rad"), 0.0) << r;
    ASSERT_EQ(run.at(r, "throttle"), 0.0) << r;
    ASSERT_EQ(run.at(r, "brake"), kSafeStateBrake) << r;
  }
}

TEST(Drive, AClientThatStopsPutsTheCarInTheSafeStateWithinTheTimeout) {
  const auto dir = freshDirectory("timeout");
  Receiver rx;
  const std::uint16_t in_port = testing::freeUdpPort();
  auto args = driveArgs(testing::liveManeuver(dir, 2.0, "live"), in_port, rx.socket.localPort());
  args.insert(args.end(), {"--input-timeout", "0.1"});
  ChildProcess drive(args, dir);
  ASSERT_TRUE(rx.awaitFirst(drive, 60s)) << readText(dir / "err.txt");
  UdpSocket tx = UdpSocket::connected({"127.0.0.1", in_port});
  InputPacket p;
  p.steering = 0.1;
  p.throttle = 0.5;
  for (std::uint64_t k = 1; k <= 50; ++k) {  // 0.5 s at 100 Hz, then silence
    p.sequence = k;
    tx.send(encodeInputPacket(p));
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(drive.wait(30s), 0) << readText(dir / "err.txt");
  const nlohmann::json summary = readJson(dir / "summary.json");
  EXPECT_EQ(summary["inputs"]["timeouts"], 1) << summary.dump();
  EXPECT_TRUE(summary["inputs"]["safe_state_at_end"].get<bool>());
  const Csv run = readCsv(dir / "run.csv");
  std::optional<double> last_live, first_safe_after;
  for (std::size_t r = 0; r < run.rows.size(); ++r) {
    const bool live = run.at(r, "throttle") == 0.5;
    if (live) last_live = run.at(r, "t_s");
    if (!live && last_live && !first_safe_after) first_safe_after = run.at(r, "t_s");
  }
  ASSERT_TRUE(last_live && first_safe_after);
  // The last packet's step is at most a packet interval before the timeout starts; the safe
  // state follows within the timeout and a step (the loop keeps to the clock: no deadline
  // misses are expected at this load, and each would add at most a step's work).
  EXPECT_LE(*first_safe_after - *last_live,
            0.1 + 0.002 + 0.001 * summary["missed_deadlines"].get<double>());
  const std::size_t end = run.rows.size() - 2;  // the run's last row, before the sample beyond
  EXPECT_EQ(run.at(end, "brake"), kSafeStateBrake);
  EXPECT_EQ(run.at(end, "throttle"), 0.0);
  EXPECT_EQ(run.at(end, "steering_wheel_angle_rad"), 0.1) << "the steering is held";
}

TEST(Drive, SigtermEndsTheRunWithItsSummaryAndRecord) {
  const auto dir = freshDirectory("sigterm");
  Receiver rx;
  ChildProcess drive(driveArgs(testing::liveManeuver(dir, 60.0, "live"), testing::freeUdpPort(),
                               rx.socket.localPort()),
                     dir);
  ASSERT_TRUE(rx.awaitFirst(drive, 60s)) << readText(dir / "err.txt");
  std::this_thread::sleep_for(300ms);
  drive.signal(SIGTERM);
  ASSERT_EQ(drive.wait(10s), 0) << readText(dir / "err.txt");
  const nlohmann::json summary = readJson(dir / "summary.json");
  EXPECT_EQ(summary["ended_by"], "signal");
  const long steps = summary["steps"];
  EXPECT_GT(steps, 200);
  EXPECT_LT(steps, 20000);
  EXPECT_EQ(readCsv(dir / "run.csv").rows.size(), static_cast<std::size_t>(steps + 2));
}

TEST(Drive, AVirtualSteeringWheelSteersTheRecordedRun) {
  const auto dir = freshDirectory("joystick");
  setenv("SDL_VIDEODRIVER", "dummy", 1);
  ASSERT_EQ(SDL_InitSubSystem(SDL_INIT_JOYSTICK), 0) << SDL_GetError();
  const int index = SDL_JoystickAttachVirtual(SDL_JOYSTICK_TYPE_WHEEL, 3, 4, 0);
  ASSERT_GE(index, 0) << SDL_GetError();
  SDL_Joystick* wheel = SDL_JoystickOpen(index);
  ASSERT_NE(wheel, nullptr) << SDL_GetError();
  SDL_JoystickSetVirtualAxis(wheel, 0, 16384);   // steering half left
  SDL_JoystickSetVirtualAxis(wheel, 1, -32768);  // throttle released
  SDL_JoystickSetVirtualAxis(wheel, 2, -32768);  // brake released
  std::ofstream(dir / "wheel.yaml") << "schema: steercal.joystick/1\n"
                                       "steering: {axis: 0, full_scale_deg: 90}\n"
                                       "throttle: {axis: 1, released: -1, pressed: 1}\n"
                                       "brake: {axis: 2, released: -1, pressed: 1}\n"
                                       "force_feedback: {gain: 1.0, max_torque_nm: 5}\n";
  // The phases follow the run's simulated time, read from its state packets, so that a slow
  // build (a sanitizer's) sees them at the same times.
  Receiver rx;
  const auto awaitSimulatedTime = [&](double t) {
    const auto limit = std::chrono::steady_clock::now() + 60s;
    for (double now = 0.0; now < t && std::chrono::steady_clock::now() < limit;) {
      rx.drain();
      if (!rx.packets.empty())
        now = std::bit_cast<double>(get64(rx.packets.back(), kOutputPacketHeaderSize));
      std::this_thread::sleep_for(1ms);
    }
  };
  cli::testing::CommandRun result{};
  std::thread loop([&] {
    result = cli::testing::run(
        {"drive", "--vehicle", kReference.string(), "--maneuver",
         testing::liveManeuver(dir, 2.0, "live").string(), "--input",
         "joystick:" + std::to_string(index), "--joystick-map", (dir / "wheel.yaml").string(),
         "--record", (dir / "run.csv").string(), "--send",
         "udp:127.0.0.1:" + std::to_string(rx.socket.localPort()), "--send-rate", "100"});
  });
  awaitSimulatedTime(0.5);
  SDL_JoystickSetVirtualAxis(wheel, 0, -8192);  // a quarter right
  SDL_JoystickSetVirtualAxis(wheel, 2, 32767);  // full brake
  awaitSimulatedTime(1.2);
  SDL_JoystickSetVirtualAxis(wheel, 2, -32768);  // the brake released,
  SDL_JoystickDetachVirtual(index);              // and the wheel unplugged
  loop.join();
  SDL_JoystickClose(wheel);
  SDL_QuitSubSystem(SDL_INIT_JOYSTICK);
  ASSERT_EQ(result.code, 0) << result.err;
  EXPECT_NE(result.err.find("has no force feedback"), std::string::npos) << result.err;
  const nlohmann::json summary = nlohmann::json::parse(result.out);
  EXPECT_TRUE(summary["inputs"]["safe_state_at_end"].get<bool>()) << summary.dump();
  EXPECT_EQ(summary["inputs"]["timeouts"], 1);
  const Csv run = readCsv(dir / "run.csv");
  ASSERT_EQ(run.rows.size(), 2002u);
  // Unplugged, the wheel's axes read 0: the run goes to the safe state, not to half throttle.
  EXPECT_EQ(run.at(2000, "brake"), kSafeStateBrake);
  EXPECT_EQ(run.at(2000, "throttle"), 0.0);
  EXPECT_EQ(run.at(2000, "steering_wheel_angle_rad"), -8192.0 / 32767.0 * std::numbers::pi / 2.0);
  const double half_left = 16384.0 / 32767.0 * std::numbers::pi / 2.0,
               quarter_right = -8192.0 / 32767.0 * std::numbers::pi / 2.0;
  // The run starts from the centred wheel; the first sample reaches the car two steps on.
  EXPECT_EQ(run.at(1, "steering_wheel_angle_rad"), 0.0);
  EXPECT_EQ(run.at(2, "steering_wheel_angle_rad"), half_left);
  EXPECT_EQ(run.at(1000, "steering_wheel_angle_rad"), quarter_right);
  EXPECT_EQ(run.at(1000, "brake"), 1.0);
  EXPECT_EQ(run.at(1, "brake"), 0.0);
}

}  // namespace
}  // namespace steercal::realtime

namespace steercal::realtime {
namespace {

// `--input file:` reads its table as `simulate --inputs` does, each sample reaching the car
// two steps after the step that took it.
TEST(Drive, ARecordedTableDrivesTheRunTwoStepsBehindItsSamples) {
  const auto dir = freshDirectory("file_input");
  std::ofstream(dir / "table.csv") << "t_s,steering_wheel_angle_rad,throttle,brake\n"
                                      "0,0,0,0\n0.1,0.2,0.5,0\n1,0.2,0.5,0\n";
  const cli::testing::CommandRun r = cli::testing::run(
      {"drive", "--vehicle", testing::kReference.string(), "--maneuver",
       testing::liveManeuver(dir, 0.3, "live").string(), "--input",
       "file:" + (dir / "table.csv").string(), "--record", (dir / "run.csv").string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const Csv run = readCsv(dir / "run.csv");
  ASSERT_EQ(run.rows.size(), 302u);
  EXPECT_NEAR(run.at(52, "steering_wheel_angle_rad"), 0.1, 1e-15) << "the sample at 0.050 s";
  EXPECT_EQ(run.at(200, "steering_wheel_angle_rad"), 0.2);
  EXPECT_NEAR(run.at(50, "throttle"), 0.25, 1e-15) << "the pedals at once";
  EXPECT_EQ(run.at(200, "throttle"), 0.5);
}

}  // namespace
}  // namespace steercal::realtime

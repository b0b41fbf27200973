// steercal drive: a vehicle model against the clock, for a driving simulator
// (docs/realtime.md): fixed-rate steps on the monotonic clock, the driver's inputs from UDP,
// a steering wheel or a table, the state out by UDP, a record that `simulate --inputs`
// replays bit for bit, and a JSON summary of the timing.

#include <fmt/format.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "steercal/commands.hpp"
#include "steercal/common/atomic_file.hpp"
#include "steercal/common/version.hpp"
#include "steercal/dynamics/vehicle/maneuver.hpp"
#include "steercal/dynamics/vehicle/model_registry.hpp"
#include "steercal/realtime/file_input.hpp"
#include "steercal/realtime/fixed_rate_loop.hpp"
#include "steercal/realtime/joystick_input.hpp"
#include "steercal/realtime/run_recorder.hpp"
#include "steercal/realtime/udp_input.hpp"
#include "steercal/set_vehicle_check.hpp"
#include "steercal/simulate_options.hpp"

namespace steercal::cli {
namespace {

using namespace steercal::realtime;

struct DriveArguments {
  std::string vehicle, maneuver, model = "1", coeffs;
  double rate = 1000.0;
  std::optional<double> duration;
  std::string input = "none", joystick_map;
  double input_timeout = 0.1;
  std::string send, record, summary;
  double send_rate = 0.0;
  std::vector<double> cueing_point{0.0, 0.0, 0.0};
  bool realtime = false;
  std::optional<int> cpu;
  double status_interval = 1.0;
  bool strict = false;
};

// SIGINT and SIGTERM during the loop: a flag the loop reads every step; the handler does
// nothing else (async-signal-safe).
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void requestStop(int) {
  g_stop.store(true, std::memory_order_relaxed);
}

/// The stop handlers for the loop's lifetime, the program's own before and after.
class StopOnSignals {
 public:
  StopOnSignals() {
    g_stop = false;
    struct sigaction action {};
    action.sa_handler = requestStop;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopOnSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

/// What --realtime and --cpu obtained.
struct Scheduling {
  bool memory_locked = false, sched_fifo = false;
  std::optional<int> cpu;
};

/// --realtime and --cpu: what the process could have, said once. Neither is needed to run.
Scheduling applyScheduling(const DriveArguments& args) {
  Scheduling got;
  if (args.cpu) {
    const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    if (*args.cpu < 0 || *args.cpu >= cpus)
      throw CommandError(
          fmt::format("--cpu {}: this machine's CPUs are 0 to {}", *args.cpu, cpus - 1));
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(*args.cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) == 0)
      got.cpu = *args.cpu;
    else
      std::cerr << fmt::format("steercal drive: --cpu {}: not pinned ({}); running unpinned\n",
                               *args.cpu, std::strerror(errno));
  }
  if (!args.realtime) return got;
  got.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  if (!got.memory_locked)
    std::cerr << fmt::format(
        "steercal drive: --realtime: memory not locked (mlockall: {}); running without it\n",
        std::strerror(errno));
  sched_param priority{};
  priority.sched_priority = 80;
  got.sched_fifo = sched_setscheduler(0, SCHED_FIFO, &priority) == 0;
  if (!got.sched_fifo)
    std::cerr << fmt::format(
        "steercal drive: --realtime: no SCHED_FIFO priority ({}); running at normal priority "
        "(docs/realtime.md, \"Real-time priority\")\n",
        std::strerror(errno));
  return got;
}

std::unique_ptr<InputSource> makeInput(const DriveArguments& args, const LiveVehicle& car,
                                       const dynamics::Maneuver& maneuver) {
  const std::string& in = args.input;
  if (in == "none") return nullptr;
  if (in.rfind("udp:", 0) == 0)
    return std::make_unique<UdpInput>(
        UdpEndpoint::parse(in.substr(4), "--input udp"),
        car.torqueSteered() ? SteeringKind::Torque : SteeringKind::Angle, args.input_timeout,
        car.forwardGears());
  if (in.rfind("file:", 0) == 0)
    return std::make_unique<FileInput>(in.substr(5), maneuver, car.forwardGears());
  if (in == "joystick" || in.rfind("joystick:", 0) == 0) {
    int index = 0;
    if (in.size() > 9) {
      try {
        std::size_t used = 0;
        index = std::stoi(in.substr(9), &used);
        if (used != in.size() - 9) throw std::invalid_argument("trailing text");
      } catch (const std::exception&) {
        throw CommandError("--input " + in + ": expected joystick or joystick:INDEX");
      }
    }
    if (maneuver.steering.input == dynamics::SteeringInput::Rack)
      throw CommandError("--input " + in + ": " + args.maneuver +
                         " steers by the rack (steering.input: rack), and a joystick turns a "
                         "steering wheel; give the maneuver steering.input: steering_wheel or "
                         "steering_wheel_torque");
    if (args.joystick_map.empty())
      throw CommandError("--input " + in +
                         " needs --joystick-map FILE: which axes steer and brake "
                         "(docs/realtime.md, \"Joystick mapping\")");
    auto joystick = std::make_unique<JoystickInput>(index, loadJoystickMapping(args.joystick_map),
                                                    car.torqueSteered(), car.forwardGears());
    if (!joystick->feedbackNote().empty())
      std::cerr << "steercal drive: no force feedback: " << joystick->feedbackNote() << '\n';
    return joystick;
  }
  throw CommandError("--input '" + in +
                     "': expected none, udp:ADDR:PORT, joystick[:INDEX] or file:PATH");
}

nlohmann::json percentiles(const TimeHistogram& h) {
  return {{"p50", 1e-3 * h.quantile(0.5)},
          {"p99", 1e-3 * h.quantile(0.99)},
          {"p99_9", 1e-3 * h.quantile(0.999)},
          {"max", 1e-3 * h.max()},
          {"count", h.count()}};
}

/// The state sent out, every `every` steps.
struct Sender {
  std::optional<UdpSocket> socket;
  long every = 1;
  std::uint64_t sequence = 0;
  long failures = 0;
  std::array<std::uint8_t, kOutputPacketSize> packet{};
  void maybeSend(long step, const VehicleOutputs& out) {
    if (!socket || (step + 1) % every != 0) return;
    encodeOutputPacket(sequence++, out, packet);
    if (!socket->send(packet)) ++failures;
  }
};

Sender makeSender(const DriveArguments& args) {
  Sender sender;
  if (args.send.empty()) return sender;
  if (args.send.rfind("udp:", 0) != 0)
    throw CommandError("--send '" + args.send + "': expected udp:ADDR:PORT");
  const double rate = args.send_rate > 0.0 ? args.send_rate : args.rate;
  const double every = args.rate / rate;
  // A rate typed to five digits (333.33 Hz for every third step of 1 kHz) is meant exactly.
  if (std::abs(every - std::round(every)) > 1e-4 * every || every < 0.5)
    throw CommandError(fmt::format(
        "--send-rate {:g} Hz: the loop runs at {:g} Hz and sends after whole steps, so the "
        "send rate must divide it (such as {:g} Hz)",
        rate, args.rate, args.rate / std::max(1.0, std::round(every))));
  sender.every = std::lround(every);
  sender.socket.emplace(UdpSocket::connected(UdpEndpoint::parse(args.send.substr(4), "--send")));
  return sender;
}

/// The option checks CLI11's validators do not make: ranges, and options that need others.
void checkDriveArguments(const DriveArguments& args) {
  const auto refuse = [](const std::string& why) { throw CommandError(why); };
  if (args.rate > 1e6)
    refuse(fmt::format("--rate {:g} Hz: at most 1e+06 Hz (a step of 1 µs)", args.rate));
  if (args.duration && *args.duration * args.rate < 1.0)
    refuse(fmt::format("--duration {:g} s: shorter than one step of {:g} s", *args.duration,
                       1.0 / args.rate));
  if (args.duration && *args.duration > 1e7)
    refuse(fmt::format("--duration {:g} s: at most 1e+07 s (116 days)", *args.duration));
  if (args.status_interval > 86400.0)
    refuse(fmt::format("--status-interval {:g} s: at most 86400 s (a day)", args.status_interval));
  if (args.send_rate > 0.0 && args.send.empty())
    refuse("--send-rate needs --send udp:ADDR:PORT, the address the state goes to");
  if (!args.record.empty() && args.record == args.summary)
    refuse("--record and --summary name the same file, " + args.record);
  const dynamics::VehicleModelEntry* entry = dynamics::findVehicleModel(args.model);
  if (entry && entry->needs_coefficients && args.coeffs.empty())
    refuse("--model " + args.model + " needs --coeffs PREFIX: " + coefficientSetText(*entry));
}

/// An output's directory, made if missing (as simulate makes its --out's).
void makeParentDirectory(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!path.empty() && !parent.empty()) std::filesystem::create_directories(parent);
}

/// The record's last rows (the end, and the sample beyond it) and its commit; the error, if
/// any, so that the summary is written first.
std::string finishRecord(RunRecorder& recorder, const LiveVehicle& car, RecordRow& row) {
  row.applied = car.appliedNow();
  recorder.push(row, g_stop);
  row.applied = car.appliedAhead();
  row.has_outputs = false;
  recorder.push(row, g_stop);
  try {
    recorder.finish();
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

nlohmann::json runSummary(const DriveArguments& args, const LiveVehicle& car,
                          const LoopStatistics& stats, const Scheduling& scheduling) {
  return {{"steercal", kToolVersion},
          {"vehicle", args.vehicle},
          {"maneuver", args.maneuver},
          {"model", args.model},
          {"rate_hz", args.rate},
          {"steps", stats.steps},
          {"simulated_s", car.outputs().time_s},
          {"wall_s", stats.wall_s},
          {"real_time_ratio", stats.wall_s > 0 ? car.outputs().time_s / stats.wall_s : 0.0},
          {"missed_deadlines", stats.missed_deadlines},
          {"overruns", stats.overruns},
          {"resyncs", stats.resyncs},
          {"resync_skipped_s", stats.skipped_s},
          {"compute_us", percentiles(stats.compute)},
          {"compute_cpu_us", percentiles(stats.compute_cpu)},
          {"wakeup_latency_us", percentiles(stats.wakeup)},
          {"scheduling",
           {{"realtime_requested", args.realtime},
            {"memory_locked", scheduling.memory_locked},
            {"sched_fifo", scheduling.sched_fifo},
            {"cpu", scheduling.cpu ? nlohmann::json(*scheduling.cpu) : nlohmann::json()}}}};
}

/// Models 4 and 4k outside their set's validity: in the summary, and said on stderr.
void addRangeViolations(const LiveVehicle& car, nlohmann::json& summary) {
  if (car.rangeViolations() == 0) return;
  summary["outside_coefficient_range"] = {{"steps", car.rangeViolations()},
                                          {"first", car.firstRangeViolation()}};
  std::cerr << fmt::format(
      "steercal drive: warning: {} steps ended outside the coefficient set's validity range, "
      "where its functions extrapolate; the first: {}\n",
      car.rangeViolations(), car.firstRangeViolation());
}

nlohmann::json inputSummary(const std::string& source, const InputSource& input) {
  const InputCounters c = input.counters();
  nlohmann::json s{{"source", source},
                   {"received", c.received},
                   {"accepted", c.accepted},
                   {"dropped", c.dropped},
                   {"malformed", c.malformed},
                   {"timeouts", c.timeouts},
                   {"safe_state_at_end", input.safeState()}};
  if (!input.lastProblem().empty()) s["last_malformed"] = input.lastProblem();
  return s;
}

void runDrive(const DriveArguments& args) {
  checkDriveArguments(args);
  if (!args.coeffs.empty()) {
    const LoadedVehicle loaded = loadVehicleFileWithDigest(args.vehicle);
    checkSetIsForVehicle("drive", args.coeffs, args.vehicle, loaded, args.strict);
  }
  LiveVehicleOptions options;
  options.model = args.model;
  options.coefficients = args.coeffs;
  options.step_s = 1.0 / args.rate;
  options.cueing_point_m = {args.cueing_point[0], args.cueing_point[1], args.cueing_point[2]};
  LiveVehicle car(args.vehicle, args.maneuver, options);
  const dynamics::Maneuver maneuver = dynamics::loadManeuverFile(args.maneuver);
  const double duration = args.duration.value_or(maneuver.duration);
  std::unique_ptr<InputSource> input = makeInput(args, car, maneuver);
  Sender sender = makeSender(args);
  makeParentDirectory(args.record);
  makeParentDirectory(args.summary);
  std::optional<RunRecorder> recorder;
  if (!args.record.empty()) recorder.emplace(args.record, dynamics::recordedColumns(maneuver));
  std::optional<AtomicOutputFile> summary_file;
  if (!args.summary.empty()) summary_file.emplace(args.summary);

  LoopOptions loop;
  loop.rate_hz = args.rate;
  loop.max_steps = std::max(1L, static_cast<long>(std::llround(duration * args.rate)));
  loop.status_interval_s = args.status_interval;
  RecordRow row;
  car.channels(row.channels.data());
  std::string failure;
  LoopStatistics stats;
  const Scheduling scheduling = applyScheduling(args);
  {
    const StopOnSignals signals;
    const auto step = [&](long k) {
      const VehicleOutputs& before = car.outputs();
      const DriverControls controls =
          input ? input->sample(before.time_s, monotonicNow(), before.gear) : DriverControls{};
      try {
        const VehicleOutputs& out = car.step(controls);
        if (recorder) {
          row.applied = car.applied();
          recorder->push(row, g_stop);
          car.channels(row.channels.data());
        }
        sender.maybeSend(k, out);
        if (input) input->feedback(out.steering_feedback_torque_nm);
      } catch (const LiveVehicleError& e) {
        failure = e.what();
        return false;
      }
      return true;
    };
    const bool tty = isatty(STDERR_FILENO) == 1;
    const auto status = [&](const LoopStatistics& s, double wall) {
      std::cerr << fmt::format(
          "{}t = {:.2f} s, real time x{:.3f}, step p50 {:.0f} us, p99 {:.0f} us, max {:.0f} us, "
          "{} missed{}{}{}",
          tty ? "\r" : "", car.outputs().time_s, car.outputs().time_s / wall,
          1e-3 * s.compute.quantile(0.5), 1e-3 * s.compute.quantile(0.99), 1e-3 * s.compute.max(),
          s.missed_deadlines, s.resyncs ? fmt::format(", {} resyncs", s.resyncs) : "",
          input ? ", " + input->status() : "", tty ? "   " : "\n");
    };
    runFixedRate(loop, g_stop, stats, step, status);
    if (tty) std::cerr << '\n';
  }
  const bool interrupted = g_stop.load();
  const std::string record_error = recorder ? finishRecord(*recorder, car, row) : "";
  nlohmann::json summary = runSummary(args, car, stats, scheduling);
  summary["ended_by"] = !failure.empty() ? "error" : interrupted ? "signal" : "duration";
  if (!failure.empty()) summary["error"] = failure;
  addRangeViolations(car, summary);
  if (input) summary["inputs"] = inputSummary(args.input, *input);
  if (sender.socket)
    summary["outputs"] = {
        {"send", args.send}, {"packets", sender.sequence}, {"send_failures", sender.failures}};
  if (recorder) {
    summary["record"] = {{"file", args.record},
                         {"rows", recorder->rowsWritten()},
                         {"rows_dropped", recorder->dropped()},
                         {"queue_waits", recorder->waits()}};
    if (!record_error.empty()) summary["record"]["error"] = record_error;
  }
  const std::string text = summary.dump(2) + "\n";
  if (summary_file) {
    summary_file->stream() << text;
    summary_file->commit();
  }
  std::cout << text;
  if (!failure.empty()) throw CommandError("the run stopped: " + failure);
  if (!record_error.empty()) throw CommandError("the record " + args.record + ": " + record_error);
  if (recorder && recorder->dropped() > 0)
    throw CommandError(fmt::format(
        "the record {} lost {} rows while its disk or pipe held the loop at the run's end; it "
        "does not replay the run",
        args.record, recorder->dropped()));
}

}  // namespace

void addDriveCommand(CLI::App& app) {
  auto args = std::make_shared<DriveArguments>();
  auto* c = app.add_subcommand(
      "drive", "Run a vehicle model against the clock for a driving simulator (docs/realtime.md)");
  c->add_option("--vehicle", args->vehicle, "Vehicle file (YAML)")->required();
  c->add_option("--maneuver", args->maneuver,
                "Maneuver file: the start (initial speed), the steering input and the pedals; "
                "its profiles give way to the inputs")
      ->required();
  c->add_option("--model", args->model, "1, 2, 3, 4 or 4k");
  c->add_option("--coeffs", args->coeffs, "Models 4 and 4k: the coefficient set's prefix");
  addStrictOption(*c, args->strict);
  c->add_option("--rate", args->rate, "Steps per second; each advances 1/rate s (RK4)")
      ->check(kPositiveNumber);
  c->add_option("--duration", args->duration,
                "Seconds of simulated time (default: the maneuver's duration)")
      ->check(kPositiveNumber);
  c->add_option("--input", args->input,
                "none, udp:ADDR:PORT, joystick[:INDEX] or file:PATH (docs/realtime.md)");
  c->add_option("--input-timeout", args->input_timeout,
                "UDP: seconds without a packet before the safe state")
      ->check(kPositiveNumber);
  c->add_option("--joystick-map", args->joystick_map, "Joystick mapping (YAML)");
  c->add_flag_callback(
      "--list-joysticks",
      [] {
        for (const std::string& line : listJoysticks()) std::cout << line << '\n';
        throw CLI::Success();
      },
      "List the steering wheels and gamepads SDL sees, and exit");
  c->add_flag_callback(
      "--list-packet-fields",
      [] {
        std::cout << outputPacketMarkdown();
        throw CLI::Success();
      },
      "Print the state packet's fields (field, offset, unit, description) as Markdown, and exit");
  c->add_option("--send", args->send, "Send the state to udp:ADDR:PORT");
  c->add_option("--send-rate", args->send_rate, "Packets per second (default: every step)")
      ->check(kPositiveNumber);
  c->add_option("--record", args->record,
                "Record every step's inputs and outputs (CSV; `simulate --inputs` replays it)");
  c->add_option("--summary", args->summary, "Also write the JSON summary here");
  c->add_option("--cueing-point", args->cueing_point,
                "The cueing point X Y Z, m, chassis frame (default: its origin)")
      ->expected(3)
      ->check(kFiniteNumber);
  c->add_flag("--realtime", args->realtime, "Ask for locked memory and SCHED_FIFO priority");
  c->add_option("--cpu", args->cpu, "Pin the loop to this CPU");
  c->add_option("--status-interval", args->status_interval, "Seconds between status lines")
      ->check(kPositiveNumber);
  c->callback([args] { runDrive(*args); });
}

}  // namespace steercal::cli

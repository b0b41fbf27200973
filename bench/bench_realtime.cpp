// The real-time loop at 1 kHz (docs/performance.md, "Real time"): Models 1, 4 and 4k stepped
// against the clock by the loop of `steercal drive`, and an empty loop (no model, the same
// period and clock) as the machine's baseline, one after the other in one run:
//
//   build/bench/bench_realtime [seconds per loop = 60] [coefficient directory = out/coefficients]
//
// The coefficient sets are the demo's (scripts/demo.sh): eq20_* for Model 4, 4k_* for Model
// 4k. Each step is what `drive --send` does every step: the driver's inputs (a steering sine
// sampled at 100 Hz, a little throttle), one RK4 step, and the state packet's encoding.
// Reported: missed deadlines; overruns, the steps whose own work in CPU time took longer
// than the period; the percentiles of the step's compute time (wall and CPU) and of the
// wake-up latency (how late each sleep ended after its deadline). A miss the empty loop
// also has is the machine's, not the model's, and so is a miss without an overrun.

#include <fmt/format.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <string>

#include "bench_support.hpp"
#include "steercal/realtime/fixed_rate_loop.hpp"
#include "steercal/realtime/live_vehicle.hpp"
#include "steercal/realtime/packets.hpp"

using namespace steercal;
using namespace steercal::realtime;

namespace {

constexpr double kRate = 1000.0;

void report(const std::string& name, const LoopStatistics& s) {
  const auto us = [](const TimeHistogram& h, double q) { return 1e-3 * h.quantile(q); };
  fmt::print(
      "{:<9} {:>6} steps {:>4} missed {:>3} overruns | compute p50 {:5.1f} p99 {:5.1f} p99.9 "
      "{:6.1f} max {:7.1f} us, p99 {:4.1f} % of the period; CPU time p99.9 {:6.1f} max {:6.1f} "
      "us | wake-up p50 {:5.1f} p99 {:6.1f} p99.9 {:6.1f} max {:7.1f} us\n",
      name, s.steps, s.missed_deadlines, s.overruns, us(s.compute, 0.5), us(s.compute, 0.99),
      us(s.compute, 0.999), 1e-3 * s.compute.max(), 1e-4 * us(s.compute, 0.99) / s.period_s,
      us(s.compute_cpu, 0.999), 1e-3 * s.compute_cpu.max(), us(s.wakeup, 0.5), us(s.wakeup, 0.99),
      us(s.wakeup, 0.999), 1e-3 * s.wakeup.max());
  std::fflush(stdout);
}

LoopOptions loopFor(double seconds) {
  LoopOptions o;
  o.rate_hz = kRate;
  o.max_steps = std::lround(seconds * kRate);
  o.status_interval_s = 1e9;
  return o;
}

void timeEmptyLoop(double seconds) {
  const std::atomic<bool> stop{false};
  LoopStatistics s;
  runFixedRate(
      loopFor(seconds), stop, s, [](long) { return true; }, [](const LoopStatistics&, double) {});
  report("empty", s);
}

void timeModel(const std::string& model, const std::string& coefficients, double seconds) {
  const std::string source = STEERCAL_SOURCE_DIR;
  LiveVehicleOptions options;
  options.model = model;
  options.coefficients = coefficients;
  LiveVehicle car(source + "/data/vehicles/reference.yaml",
                  source + "/data/maneuvers/drive-80kph.yaml", options);
  std::array<std::uint8_t, kOutputPacketSize> packet{};
  const std::atomic<bool> stop{false};
  LoopStatistics s;
  runFixedRate(
      loopFor(seconds), stop, s,
      [&](long k) {
        DriverControls c;
        const double t = 1e-3 * static_cast<double>(k - k % 10);
        c.steering = 0.3 * std::sin(2.0 * std::numbers::pi * 0.5 * t);
        c.throttle = 0.15;
        encodeOutputPacket(static_cast<std::uint64_t>(k), car.step(c), packet);
        bench::keep(packet);
        return true;
      },
      [](const LoopStatistics&, double) {});
  report("Model " + model, s);
}

int run(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 60.0;
  const std::string coefficients = argc > 2 ? argv[2] : "out/coefficients";
  fmt::print("{}\n", bench::machineDescription());
  fmt::print("{:g} s per loop at {:g} Hz, RK4, the reference car from 80 km/h, steered\n", seconds,
             kRate);
  timeEmptyLoop(seconds);
  timeModel("1", "", seconds);
  timeModel("4", coefficients + "/eq20", seconds);
  timeModel("4k", coefficients + "/4k", seconds);
  timeEmptyLoop(seconds);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return bench::runBenchmark(argc, argv, run);
}

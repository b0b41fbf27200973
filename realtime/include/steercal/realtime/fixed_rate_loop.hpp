#pragma once
// The fixed-rate loop of `steercal drive` (docs/realtime.md, "Timing"). Step k's period ends
// at the absolute deadline start + (k + 1)·period on the monotonic clock; the loop sleeps to
// it with clock_nanosleep(TIMER_ABSTIME), so that sleeping errors do not add up. A step that
// ends after its deadline is a missed deadline: the next step starts at once, and the
// physics still advances by exactly one period, so a run is deterministic whatever the
// machine does. A loop more than max_lag behind the clock (a stall) restarts its schedule
// from now rather than race to catch up.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <vector>

namespace steercal::realtime {

/// Nanoseconds on CLOCK_MONOTONIC.
std::int64_t monotonicNow();
/// The calling thread's CPU time, ns (CLOCK_THREAD_CPUTIME_ID): its work without the time
/// the machine gave to others.
std::int64_t threadCpuNow();

/// Durations in 100 ns bins up to 100 ms (one overflow bin above), with the exact maximum:
/// percentiles of any run length in fixed memory, allocated once.
class TimeHistogram {
 public:
  TimeHistogram();
  void add(std::int64_t ns);
  long count() const { return count_; }
  /// The q-quantile (0–1), ns: the upper edge of the bin it falls in, at most the maximum.
  double quantile(double q) const;
  double max() const { return static_cast<double>(max_); }

 private:
  static constexpr std::int64_t kBinNs = 100;
  std::vector<std::uint32_t> bins_;
  long count_ = 0;
  std::int64_t max_ = 0;
};

struct LoopOptions {
  double rate_hz = 1000.0;
  long max_steps = std::numeric_limits<long>::max();  // the duration, in steps
  double status_interval_s = 1.0;                     // at most a day
  /// How far behind the clock the loop may fall before it gives up catching up: a stall
  /// of the machine would otherwise be followed by a burst of steps faster than real time,
  /// a fast-forward for the driver. Beyond it, the schedule restarts from now (a resync).
  double max_lag_s = 0.1;
};

struct LoopStatistics {
  long steps = 0;
  long missed_deadlines = 0;
  /// Steps whose own work, in CPU time, took longer than the period: the misses that are
  /// the model's. The others are the machine's (late wake-ups, preemption).
  long overruns = 0;
  long resyncs = 0;           // times the schedule restarted from now (LoopOptions::max_lag_s)
  double skipped_s = 0.0;     // the wall time those resyncs left out
  TimeHistogram compute;      // each step's work, wall time
  TimeHistogram compute_cpu;  // the same in the thread's CPU time
  TimeHistogram wakeup;       // how late each sleep ended after its deadline
  double wall_s = 0.0;
  double period_s = 0.0;
};

/// Runs step(k) for k = 0, 1, … at the rate, until max_steps, `stop`, or step returning
/// false; status(statistics, elapsed_s) every status interval, after a step.
template <typename Step, typename Status>
void runFixedRate(const LoopOptions& options, const std::atomic<bool>& stop, LoopStatistics& s,
                  Step&& step, Status&& status);

// --- implementation ---

void sleepUntil(std::int64_t deadline_ns, const std::atomic<bool>& stop);
/// The calling thread's timer slack to 1 ns: Linux lets a normal thread's sleep end up to
/// 50 µs late by default, to merge wake-ups.
void useExactTimers();

template <typename Step, typename Status>
void runFixedRate(const LoopOptions& options, const std::atomic<bool>& stop, LoopStatistics& s,
                  Step&& step, Status&& status) {
  useExactTimers();
  const double period_ns = 1e9 / options.rate_hz;
  s.period_s = 1.0 / options.rate_hz;
  const std::int64_t first = monotonicNow();
  std::int64_t start = first;  // of step `anchor`'s period
  long anchor = 0;
  const auto interval_ns =
      static_cast<std::int64_t>(std::clamp(options.status_interval_s, 1e-6, 86400.0) * 1e9);
  const auto max_lag_ns =
      static_cast<std::int64_t>(std::clamp(options.max_lag_s, 0.0, 3600.0) * 1e9);
  std::int64_t next_status = start + interval_ns;
  for (long k = 0; k < options.max_steps && !stop.load(std::memory_order_relaxed); ++k) {
    // The CPU clock outside the wall clock's interval: reading it is a system call, about
    // 1.5 µs on this VM, which the step's wall time should not carry.
    const std::int64_t cpu_begin = threadCpuNow(), begin = monotonicNow();
    const bool go_on = step(k);
    const std::int64_t end = monotonicNow(), cpu = threadCpuNow() - cpu_begin;
    s.compute.add(end - begin);
    s.compute_cpu.add(cpu);
    if (static_cast<double>(cpu) > period_ns) ++s.overruns;
    ++s.steps;
    std::int64_t deadline =
        start + static_cast<std::int64_t>(static_cast<double>(k + 1 - anchor) * period_ns);
    if (end > deadline) ++s.missed_deadlines;
    if (end - deadline > max_lag_ns) {  // too far behind: the next period starts now
      ++s.resyncs;
      s.skipped_s += 1e-9 * static_cast<double>(end - deadline);
      start = end;
      anchor = k + 1;
      deadline = end;
    }
    if (end >= next_status) {
      s.wall_s = 1e-9 * static_cast<double>(end - first);
      status(s, s.wall_s);
      next_status = end + interval_ns;
    }
    if (!go_on) break;
    if (monotonicNow() < deadline) {
      sleepUntil(deadline, stop);
      s.wakeup.add(monotonicNow() - deadline);
    }
  }
  s.wall_s = 1e-9 * static_cast<double>(monotonicNow() - first);
}

}  // namespace steercal::realtime

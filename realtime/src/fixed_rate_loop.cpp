#include "steercal/realtime/fixed_rate_loop.hpp"

#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>

namespace steercal::realtime {

std::int64_t monotonicNow() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

std::int64_t threadCpuNow() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

void sleepUntil(std::int64_t deadline_ns, const std::atomic<bool>& stop) {
  const timespec deadline{static_cast<time_t>(deadline_ns / 1'000'000'000),
                          static_cast<long>(deadline_ns % 1'000'000'000)};
  // A signal ends the sleep early (EINTR); sleep on unless it asked the loop to stop.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &deadline, nullptr) == EINTR)
    if (stop.load(std::memory_order_relaxed)) return;
}

void useExactTimers() {
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
}

TimeHistogram::TimeHistogram() : bins_(100'000'000 / kBinNs + 1, 0) {}

void TimeHistogram::add(std::int64_t ns) {
  ns = std::max<std::int64_t>(ns, 0);
  const auto bin = std::min<std::size_t>(static_cast<std::size_t>(ns / kBinNs), bins_.size() - 1);
  if (bins_[bin] < UINT32_MAX) ++bins_[bin];  // saturates after 49 days in one bin at 1 kHz
  ++count_;
  max_ = std::max(max_, ns);
}

double TimeHistogram::quantile(double q) const {
  if (count_ == 0) return 0.0;
  const auto rank = static_cast<long>(std::ceil(q * static_cast<double>(count_)));
  long seen = 0;
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    seen += bins_[b];
    if (seen < std::max(rank, 1L)) continue;
    if (b + 1 == bins_.size()) break;  // the overflow bin: only the maximum is known
    return std::min(static_cast<double>((static_cast<std::int64_t>(b) + 1) * kBinNs),
                    static_cast<double>(max_));
  }
  return static_cast<double>(max_);
}

}  // namespace steercal::realtime

#pragma once
// Shared by the benchmark programs: the machine description and median timing.

#include <algorithm>
#include <chrono>
#include <fstream>
#include <string>
#include <vector>

namespace steercal::bench {

/// CPU model from /proc/cpuinfo, and the number of logical CPUs.
inline std::string machineDescription() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  int cpus = 0;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      ++cpus;
    }
  }
  return model + ", " + std::to_string(cpus) + " logical CPUs";
}

/// Runs `work` `repeats` times and returns the median wall time in seconds.
template <typename Work>
double medianSeconds(int repeats, Work&& work) {
  std::vector<double> times;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    work();
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::nth_element(times.begin(), times.begin() + repeats / 2, times.end());
  return times[static_cast<std::size_t>(repeats / 2)];
}

/// Keeps the optimiser from discarding a result.
template <typename T>
inline void keep(const T& value) {
  asm volatile("" : : "g"(&value) : "memory");
}

}  // namespace steercal::bench

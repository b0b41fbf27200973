#pragma once
// Shared by the benchmark programs: the machine description and median timing.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "steercal/common/timing.hpp"
#include "steercal/kinematics/sweep.hpp"

namespace steercal::bench {

using steercal::machineDescription;

/// Runs `work` `repeats` times and returns the median wall time in seconds.
template <typename Work>
double medianSeconds(int repeats, Work&& work) {
  return medianOf(repeats, [&] {
    const auto start = std::chrono::steady_clock::now();
    work();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  });
}

/// The demo grid of scripts/demo.sh: full rack travel (41) × ±80 mm of LCA_U travel (21) ×
/// ±6° of roll (11).
inline SweepGrid demoGrid(const VehicleSpec& spec) {
  const double deg = std::acos(-1.0) / 180.0;  // (bench_mbs is C++17, without <numbers>)
  return {{-spec.steering.rack_travel, spec.steering.rack_travel, 41},
          {-0.080, 0.080, 21},
          {-6 * deg, 6 * deg, 11}};
}

/// main() of a benchmark: runs it and reports an error instead of aborting.
template <typename Run>
int runBenchmark(int argc, char** argv, Run run) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}: error: {}\n", argv[0], e.what());
    return 1;
  }
}

/// Keeps the optimiser from discarding a result.
template <typename T>
inline void keep(const T& value) {
  asm volatile("" : : "g"(&value) : "memory");
}

}  // namespace steercal::bench

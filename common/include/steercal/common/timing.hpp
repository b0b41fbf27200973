#pragma once
// What the benchmark programs and `steercal bench` share: the machine's description and
// medians of repeated measurements.

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

namespace steercal {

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

/// The median of `repeats` samples, each the value `sample()` returns.
template <typename Sample>
double medianOf(int repeats, Sample&& sample) {
  std::vector<double> values;
  for (int i = 0; i < repeats; ++i) values.push_back(sample());
  std::nth_element(values.begin(), values.begin() + repeats / 2, values.end());
  return values[static_cast<std::size_t>(repeats / 2)];
}

}  // namespace steercal

#include "steercal/realtime/file_input.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "steercal/common/linear_table.hpp"

namespace steercal::realtime {

FileInput::FileInput(const std::filesystem::path& path, dynamics::SteeringInput steering)
    : table_(dynamics::loadDriverInputs(path, steering)) {}

DriverControls FileInput::sample(double t, std::int64_t, int) {
  ++counts_.received;
  ++counts_.accepted;
  const auto& times = table_.times;
  DriverControls c;
  c.steering = linearAt(times, table_.steering, t).value;
  if (table_.throttle)
    c.throttle = std::clamp(linearAt(times, *table_.throttle, t).value, 0.0, 1.0);
  if (table_.brake) c.brake = std::clamp(linearAt(times, *table_.brake, t).value, 0.0, 1.0);
  if (table_.gear) {
    // A gear holds from its sample to the next.
    const auto k = std::upper_bound(times.begin(), times.end(), t) - times.begin();
    c.gear = static_cast<int>((*table_.gear)[static_cast<std::size_t>(std::max<long>(0, k - 1))]);
  }
  return c;
}

std::string FileInput::status() const {
  return fmt::format("file, {} samples", table_.times.size());
}

}  // namespace steercal::realtime

#include "steercal/realtime/file_input.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "steercal/common/linear_table.hpp"

namespace steercal::realtime {

FileInput::FileInput(const std::filesystem::path& path, dynamics::SteeringInput steering,
                     int forward_gears)
    : table_(dynamics::loadDriverInputs(path, steering)) {
  if (!table_.gear || forward_gears == 0) return;
  for (std::size_t k = 0; k < table_.gear->size(); ++k)
    if ((*table_.gear)[k] > forward_gears)
      throw std::invalid_argument(
          fmt::format("{}: gear {} at t_s = {:g} (data row {}): the gearbox has {} forward gears",
                      path.string(), (*table_.gear)[k], table_.times[k], k + 1, forward_gears));
}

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

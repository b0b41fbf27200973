#include "steercal/realtime/file_input.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace steercal::realtime {
namespace {

/// The table, with each gear checked against the gearbox (`forward_gears`; 0: not used).
dynamics::DriverInputs checkedTable(const std::filesystem::path& path,
                                    dynamics::SteeringInput steering, int forward_gears) {
  dynamics::DriverInputs table = dynamics::loadDriverInputs(path, steering);
  if (!table.gear || forward_gears == 0) return table;
  for (std::size_t k = 0; k < table.gear->size(); ++k)
    if ((*table.gear)[k] > forward_gears)
      throw std::invalid_argument(
          fmt::format("{}: gear {} at t_s = {:g} (data row {}): the gearbox has {} forward gears",
                      path.string(), (*table.gear)[k], table.times[k], k + 1, forward_gears));
  return table;
}

}  // namespace

FileInput::FileInput(const std::filesystem::path& path, const dynamics::Maneuver& maneuver,
                     int forward_gears) {
  const dynamics::DriverInputs table = checkedTable(path, maneuver.steering.input, forward_gears);
  samples_ = table.times.size();
  played_ = dynamics::withDriverInputs(maneuver, table);
}

DriverControls FileInput::sample(double t, std::int64_t, int) {
  ++counts_.received;
  ++counts_.accepted;
  double steering = 0.0, rate = 0.0, acceleration = 0.0;
  played_.steering.evaluate(t, steering, rate, acceleration);
  const bool manual = played_.gear == dynamics::GearSelector::Manual;
  return {steering, played_.throttleAt(t), played_.brakeAt(t),
          manual ? played_.manualGearAt(t) : kGearAutomatic};
}

std::string FileInput::status() const {
  return fmt::format("file, {} samples", samples_);
}

}  // namespace steercal::realtime

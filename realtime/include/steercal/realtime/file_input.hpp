#pragma once
// The driver's inputs from a recorded table (`drive --input file:inputs.csv`): the CSV that
// `simulate --inputs` plays (driver_inputs.hpp), read as that replay reads it
// (withDriverInputs: the same lines, clamps and held gears), sampled at each step's start.
// The steering then reaches each sample two steps later than in `simulate --inputs`, as any
// live input does (live_steering.hpp).

#include <filesystem>

#include "steercal/dynamics/vehicle/driver_inputs.hpp"
#include "steercal/realtime/input_source.hpp"

namespace steercal::realtime {

class FileInput final : public InputSource {
 public:
  /// Plays the table in place of `maneuver`'s inputs. Throws DriverInputsError for a table
  /// that cannot be read, and std::invalid_argument for a gear the gearbox
  /// (`forward_gears`; 0: not used) does not have.
  FileInput(const std::filesystem::path& path, const dynamics::Maneuver& maneuver,
            int forward_gears);
  DriverControls sample(double t, std::int64_t now_ns, int engaged_gear) override;
  std::string status() const override;
  InputCounters counters() const override { return counts_; }

 private:
  dynamics::Maneuver played_;
  std::size_t samples_ = 0;
  InputCounters counts_;
};

}  // namespace steercal::realtime

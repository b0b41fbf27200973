#include "steercal/dynamics/vehicle/steering_files.hpp"

#include <optional>

#include "steercal/fit/coefficient_file.hpp"

namespace steercal::dynamics {

std::array<std::filesystem::path, 4> steeringFileNames(const std::filesystem::path& prefix) {
  std::array<std::filesystem::path, 4> names;
  std::size_t k = 0;
  for (const char* side : {"left", "right"})
    for (const char* target : {"delta", "gamma"}) {
      std::filesystem::path p = prefix;
      p += std::string("_") + target + "_" + side + ".json";
      names[k++] = p;
    }
  return names;
}

std::array<std::shared_ptr<const WheelSteeringFunctions>, 2> loadSteeringFiles(
    const std::filesystem::path& prefix) {
  const auto names = steeringFileNames(prefix);
  std::array<std::shared_ptr<const WheelSteeringFunctions>, 2> out;
  std::optional<fit::Frame> frame;
  std::optional<fit::CoefficientFile> first;  // the set's provenance, from its first file
  for (Side side : kBothSides) {
    auto functions = std::make_shared<WheelSteeringFunctions>();
    for (fit::Target target : {fit::Target::Delta, fit::Target::Gamma}) {
      const std::filesystem::path& path =
          names[2 * sideIndex(side) + (target == fit::Target::Delta ? 0 : 1)];
      const fit::CoefficientFile file = fit::readCoefficientFile(path);
      if (file.target != target || file.side != side)
        throw fit::CoefficientFileError(path.string() + ": holds " + fit::targetName(file.target) +
                                        " of the " + std::string(sideName(file.side)) +
                                        " wheel, expected " + fit::targetName(target) + " of the " +
                                        std::string(sideName(side)) + " wheel");
      if (frame && *frame != file.frame)
        throw fit::CoefficientFileError(path.string() + ": frame " + fit::frameName(file.frame) +
                                        ", but the set's other files are in the " +
                                        fit::frameName(*frame) + " frame");
      frame = file.frame;
      // One set, one form: an eq. 19 file among eq. 20 ones would steer one wheel with a
      // different function of different arguments.
      if (first && file.function.form() != first->function.form())
        throw fit::CoefficientFileError(
            path.string() + ": form " + fit::formName(file.function.form()) + ", but " +
            names[0].string() + " is " + fit::formName(first->function.form()) +
            ": the four files of a set must be one form");
      // One set, one fit: a set whose files come from different cars or grids (say, half
      // rewritten by an interrupted run) is refused rather than simulated.
      if (!first) {
        first = file;
      } else if (file.provenance.vehicle_sha256 != first->provenance.vehicle_sha256 ||
                 file.provenance.grid.rack.count != first->provenance.grid.rack.count ||
                 file.provenance.grid.height.count != first->provenance.grid.height.count ||
                 file.provenance.grid.roll.count != first->provenance.grid.roll.count ||
                 file.provenance.grid.rack.max != first->provenance.grid.rack.max ||
                 file.provenance.grid.height.max != first->provenance.grid.height.max ||
                 file.provenance.grid.roll.max != first->provenance.grid.roll.max) {
        throw fit::CoefficientFileError(
            path.string() + ": fitted to vehicle " + file.provenance.vehicle_sha256 +
            " on its own grid, but " + names[0].string() + " to vehicle " +
            first->provenance.vehicle_sha256 + ": the set mixes fits of different cars or sweeps");
      }
      (target == fit::Target::Delta ? functions->delta : functions->gamma) = file.function;
    }
    functions->frame = *frame;
    out[sideIndex(side)] = functions;
  }
  return out;
}

}  // namespace steercal::dynamics

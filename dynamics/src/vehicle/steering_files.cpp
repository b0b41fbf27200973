#include "steercal/dynamics/vehicle/steering_files.hpp"

#include <fmt/format.h>

#include <optional>

#include "steercal/fit/coefficient_file.hpp"

namespace steercal::dynamics {
namespace {

std::filesystem::path fileName(const std::filesystem::path& prefix, fit::Target target, Side side) {
  std::filesystem::path p = prefix;
  p += std::string("_") + fit::targetName(target) + "_" + std::string(sideName(side)) + ".json";
  return p;
}

constexpr std::array<fit::Target, 3> kWheelCentre{
    fit::Target::WheelCentreX, fit::Target::WheelCentreY, fit::Target::WheelCentreZ};

std::string shown(const std::optional<double>& value) {
  return value ? fmt::format("{:g}", *value) : std::string("none");
}

/// Reads the files of one set, checking each against what its name says and against the
/// set's first file: one frame, one form for δ and γ, one car and one sweep.
class SetReader {
 public:
  fit::CoefficientFile read(const std::filesystem::path& path, fit::Target target, Side side) {
    fit::CoefficientFile file = fit::readCoefficientFile(path);
    if (file.target != target || file.side != side)
      throw fit::CoefficientFileError(path.string() + ": holds " + fit::targetName(file.target) +
                                      " of the " + std::string(sideName(file.side)) +
                                      " wheel, expected " + fit::targetName(target) + " of the " +
                                      std::string(sideName(side)) + " wheel");
    if (!first_) {
      first_ = file;
      first_path_ = path;
      return file;
    }
    if (file.front_anti_roll_bar_stiffness != first_->front_anti_roll_bar_stiffness)
      throw fit::CoefficientFileError(
          path.string() + ": vehicle_parameters.front_anti_roll_bar_Nm_per_rad " +
          shown(file.front_anti_roll_bar_stiffness) + ", but " + first_path_.string() + " has " +
          shown(first_->front_anti_roll_bar_stiffness) +
          ": the files of a set carry the same vehicle parameters");
    if (file.frame != first_->frame)
      throw fit::CoefficientFileError(path.string() + ": frame " + fit::frameName(file.frame) +
                                      ", but the set's other files are in the " +
                                      fit::frameName(first_->frame) + " frame");
    // One set, one form: an eq. 19 file among eq. 20 ones would steer one wheel with a
    // different function of different arguments (the wheel path is its own polynomial).
    if (fit::isAngle(target) && file.function.form() != first_->function.form())
      throw fit::CoefficientFileError(
          path.string() + ": form " + fit::formName(file.function.form()) + ", but " +
          first_path_.string() + " is " + fit::formName(first_->function.form()) +
          ": the delta and gamma files of a set must be one form");
    // One set, one fit: a set whose files come from different cars or grids (say, half
    // rewritten by an interrupted run) is refused rather than simulated.
    const fit::CoefficientProvenance &a = file.provenance, &b = first_->provenance;
    if (a.vehicle_sha256 != b.vehicle_sha256 || a.grid.rack.count != b.grid.rack.count ||
        a.grid.height.count != b.grid.height.count || a.grid.roll.count != b.grid.roll.count ||
        a.grid.rack.max != b.grid.rack.max || a.grid.height.max != b.grid.height.max ||
        a.grid.roll.max != b.grid.roll.max)
      throw fit::CoefficientFileError(path.string() + ": fitted to vehicle " + a.vehicle_sha256 +
                                      " on its own grid, but " + first_path_.string() +
                                      " to vehicle " + b.vehicle_sha256 +
                                      ": the set mixes fits of different cars or sweeps");
    return file;
  }
  fit::Frame frame() const { return first_->frame; }
  std::optional<double> frontAntiRollBar() const { return first_->front_anti_roll_bar_stiffness; }

 private:
  std::optional<fit::CoefficientFile> first_;
  std::filesystem::path first_path_;
};

}  // namespace

std::array<std::filesystem::path, 4> steeringFileNames(const std::filesystem::path& prefix) {
  std::array<std::filesystem::path, 4> names;
  std::size_t k = 0;
  for (Side side : kBothSides)
    for (fit::Target target : {fit::Target::Delta, fit::Target::Gamma})
      names[k++] = fileName(prefix, target, side);
  return names;
}

std::array<std::filesystem::path, 6> wheelPathFileNames(const std::filesystem::path& prefix) {
  std::array<std::filesystem::path, 6> names;
  std::size_t k = 0;
  for (Side side : kBothSides)
    for (fit::Target target : kWheelCentre) names[k++] = fileName(prefix, target, side);
  return names;
}

std::array<std::shared_ptr<const WheelSteeringFunctions>, 2> loadSteeringFiles(
    const std::filesystem::path& prefix, bool with_wheel_path) {
  SetReader reader;
  std::array<std::shared_ptr<const WheelSteeringFunctions>, 2> out;
  for (Side side : kBothSides) {
    auto functions = std::make_shared<WheelSteeringFunctions>();
    functions->delta =
        reader.read(fileName(prefix, fit::Target::Delta, side), fit::Target::Delta, side).function;
    functions->gamma =
        reader.read(fileName(prefix, fit::Target::Gamma, side), fit::Target::Gamma, side).function;
    if (with_wheel_path) {
      functions->wheel_centre.emplace();
      for (std::size_t i = 0; i < kWheelCentre.size(); ++i)
        (*functions->wheel_centre)[i] =
            reader.read(fileName(prefix, kWheelCentre[i], side), kWheelCentre[i], side).function;
    }
    functions->frame = reader.frame();
    functions->front_anti_roll_bar_stiffness = reader.frontAntiRollBar();
    out[sideIndex(side)] = functions;
  }
  return out;
}

}  // namespace steercal::dynamics

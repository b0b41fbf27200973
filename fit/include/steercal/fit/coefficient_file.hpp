#pragma once
// Coefficient files (JSON, schema `steercal.coefficients/1`): a fitted steering or camber
// function as the real-time model loads it, with its validity ranges, fit statistics and
// provenance. The format is documented in docs/coefficient-file.md.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "steercal/common/input_error.hpp"
#include "steercal/fit/fit.hpp"
#include "steercal/fit/steering_function.hpp"
#include "steercal/kinematics/sweep.hpp"
#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::fit {

inline constexpr const char* kCoefficientSchema = "steercal.coefficients/1";

struct CoefficientProvenance {
  std::string sweep_file;
  std::string vehicle_file;
  std::string vehicle_sha256;
  std::string tool_version;
  SweepGrid grid;
};

/// One calibration step applied after the fit (`steercal crv`, `steercal tune`): what it
/// changed, against what, and the objective before and after.
struct CalibrationRecord {
  std::string step;                          // "crv" or "tune"
  std::string description;                   // what the step changed
  std::string vehicle_file, vehicle_sha256;  // the car it simulated (not necessarily the fit's)
  std::vector<std::string> training;         // the maneuvers it ran, with their speeds
  std::string objective;                     // the objective's definition
  double objective_before = 0.0, objective_after = 0.0;
  std::vector<std::pair<std::string, double>> parameters;  // the values it chose
};

struct CoefficientFile {
  SteeringFunction function;
  Target target = Target::Delta;
  Side side = Side::Left;
  Frame frame = Frame::Road;
  Loss loss = Loss::None;
  double loss_scale = 0.0;
  VariableScaling scaling;
  FitStatistics statistics;
  int solver_iterations = 0;
  std::string solver_termination;  // Ceres' message
  CoefficientProvenance provenance;
  std::vector<CalibrationRecord> calibration;  // in the order applied; empty for a plain fit
  /// A vehicle parameter the calibration tuned with the set, which replaces the vehicle file's
  /// for the model that reads it: the front anti-roll bar, N·m/rad on the LCA angle
  /// difference. Every file of a set carries the same.
  std::optional<double> front_anti_roll_bar_stiffness;
};

class CoefficientFileError : public InputFileError {
 public:
  CoefficientFileError(std::string file, std::vector<std::string> problems)
      : InputFileError("coefficient", std::move(file), std::move(problems)) {}
  /// A problem of a set of files, not of one place in one file.
  explicit CoefficientFileError(const std::string& message) : InputFileError(message) {}
};

/// The file's text: deterministic, and every number written so it reads back bit for bit.
std::string coefficientFileText(const CoefficientFile& file);
/// coefficientFileText, read back before it is written: a file that would not read back
/// (a non-finite value, say) is an error naming `path`, and nothing is written.
std::string checkedCoefficientFileText(const CoefficientFile& file,
                                       const std::filesystem::path& path);
/// Writes atomically (temporary file, then rename), after checking that the text reads
/// back: a file steercal writes is always one it can load.
void writeCoefficientFile(const CoefficientFile& file, const std::filesystem::path& path);

/// Throws CoefficientFileError listing every problem, each naming the file, the line, the
/// field, the value and what was expected: unknown schema, unknown or duplicate keys,
/// missing or extra coefficients, non-finite numbers, ranges without zero.
CoefficientFile parseCoefficientFile(const std::string& text, const std::string& source_name);
CoefficientFile readCoefficientFile(const std::filesystem::path& path);

}  // namespace steercal::fit

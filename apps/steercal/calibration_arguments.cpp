#include "steercal/calibration_arguments.hpp"

#include "steercal/commands.hpp"

namespace steercal::cli {

calibration::CoefficientSet readCoefficientSetOfForm(const std::string& prefix, fit::Form form,
                                                     const std::string& why) {
  calibration::CoefficientSet set = calibration::readCoefficientSet(prefix);
  for (const auto& file : set.files)
    if (file.function.form() != form)
      throw CommandError("--coeffs " + prefix + " holds " + fit::formName(file.function.form()) +
                         " files; " + why);
  return set;
}

std::filesystem::path reportDirectory(const std::string& report, const std::filesystem::path& out) {
  if (!report.empty()) return report;
  return out.parent_path().empty() ? std::filesystem::path(".") : out.parent_path();
}

}  // namespace steercal::cli

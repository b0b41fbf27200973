#pragma once
// What `crv` and `tune` share on the command line: the coefficient set they start from and
// where their reports go.

#include <filesystem>
#include <string>

#include "steercal/calibration/steering_set.hpp"

namespace steercal::cli {

/// The set of --coeffs PREFIX, every file in `form`; otherwise a CommandError that says `why`
/// the command needs that form.
calibration::CoefficientSet readCoefficientSetOfForm(const std::string& prefix, fit::Form form,
                                                     const std::string& why);

/// --report if given, else the directory of --out (the current one for a bare prefix).
std::filesystem::path reportDirectory(const std::string& report, const std::filesystem::path& out);

}  // namespace steercal::cli

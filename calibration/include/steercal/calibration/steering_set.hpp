#pragma once
// Model 4's four steering functions as the calibration changes them: the coefficient files
// of a prefix (PREFIX_{delta,gamma}_{left,right}.json), the functions built from them, and
// the edits C_r(V) and tuning make, applied to both wheels alike so that the right wheel
// stays the mirror image of the left.

#include <array>
#include <filesystem>
#include <functional>
#include <memory>

#include "steercal/dynamics/vehicle/vehicle_model.hpp"
#include "steercal/fit/coefficient_file.hpp"

namespace steercal::calibration {

using SteeringSet = std::array<std::shared_ptr<const dynamics::WheelSteeringFunctions>, 2>;

struct CoefficientSet {
  std::array<fit::CoefficientFile, 4>
      files;  // left δ, left γ, right δ, right γ (steeringFileNames order)
  SteeringSet functions() const;
};

/// Reads and checks the four files of a prefix (dynamics::loadSteeringFiles' checks).
CoefficientSet readCoefficientSet(const std::filesystem::path& prefix);
/// Writes the four files atomically, each read back before it replaces anything.
void writeCoefficientSet(const CoefficientSet& set, const std::filesystem::path& prefix);

/// Every function of the set with its coefficients replaced by edit(target, monomial, value).
using CoefficientEdit = std::function<double(fit::Target, const fit::Monomial&, double)>;
SteeringSet editedSet(const SteeringSet& set, const CoefficientEdit& edit);
/// The δ functions' C_r(V) coefficients set to c (eq. 19, or eq. 20 tuned with C_r).
SteeringSet withCorrection(const SteeringSet& set, const std::array<double, 4>& c);
/// Fresh copies (each run counts its own out-of-range calls).
SteeringSet copied(const SteeringSet& set);

}  // namespace steercal::calibration

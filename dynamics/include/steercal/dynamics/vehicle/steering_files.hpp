#pragma once
// Model 4's steering and camber functions from coefficient files (fit/coefficient_file.hpp):
// a set is named by its prefix, PREFIX_{delta,gamma}_{left,right}.json, as `steercal fit
// --side both` writes them.

#include <array>
#include <filesystem>
#include <memory>

#include "steercal/dynamics/vehicle/vehicle_model.hpp"

namespace steercal::dynamics {

/// Reads the four files and checks that each holds what its name says (target and side)
/// and that all four share one frame. Throws fit::CoefficientFileError naming the file.
std::array<std::shared_ptr<const WheelSteeringFunctions>, 2> loadSteeringFiles(
    const std::filesystem::path& prefix);

/// The four file names of a prefix, left δ, left γ, right δ, right γ.
std::array<std::filesystem::path, 4> steeringFileNames(const std::filesystem::path& prefix);

}  // namespace steercal::dynamics

#pragma once
// Model 4's steering and camber functions from coefficient files (fit/coefficient_file.hpp):
// a set is named by its prefix, PREFIX_{delta,gamma}_{left,right}.json, as `steercal fit
// --side both` writes them. Model 4k's set adds the wheel path,
// PREFIX_{wc_x,wc_y,wc_z}_{left,right}.json, all ten files in the chassis frame.

#include <array>
#include <filesystem>
#include <memory>

#include "steercal/dynamics/vehicle/vehicle_model.hpp"

namespace steercal::dynamics {

/// Reads the four files (ten `with_wheel_path`) and checks that each holds what its name says
/// (target and side) and that all share one frame, one car and one sweep, and the δ and γ
/// files one form. Throws fit::CoefficientFileError naming the file.
std::array<std::shared_ptr<const WheelSteeringFunctions>, 2> loadSteeringFiles(
    const std::filesystem::path& prefix, bool with_wheel_path = false);

/// The four file names of a prefix, left δ, left γ, right δ, right γ.
std::array<std::filesystem::path, 4> steeringFileNames(const std::filesystem::path& prefix);
/// Model 4k's six wheel-path file names: left x, y, z, right x, y, z.
std::array<std::filesystem::path, 6> wheelPathFileNames(const std::filesystem::path& prefix);

}  // namespace steercal::dynamics

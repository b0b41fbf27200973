#pragma once
// Angle conversions. Everything inside steercal is SI (radians); degrees appear only at the
// edges: input files with a _deg suffix, reports and tables.

#include <numbers>

namespace steercal {

inline constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;
inline constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

}  // namespace steercal

#pragma once
// Angle and speed conversions. Everything inside steercal is SI (radians, rad/s); degrees and
// rpm appear only at the edges: input files with a _deg or _rpm suffix, reports and tables.

#include <numbers>

namespace steercal {

inline constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;
inline constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
inline constexpr double kRadiansPerSecondPerRpm = 2.0 * std::numbers::pi / 60.0;

}  // namespace steercal

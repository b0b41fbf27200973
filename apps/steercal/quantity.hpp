#pragma once
// Command-line quantities: SI numbers, or numbers with a unit suffix (mm, m, deg, rad),
// and MIN:MAX:N ranges of them, as in `--roll -6deg:6deg:5`.

#include <stdexcept>
#include <string>
#include <string_view>

#include "steercal/kinematics/sweep.hpp"

namespace steercal::cli {

enum class Dimension { Length, Angle };

class QuantityError : public std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// "0.01" (SI), "10mm", "0.01m", "-6deg", "0.1rad". Throws QuantityError naming the option,
/// the text and the units it accepts.
double parseQuantity(std::string_view option, std::string_view text, Dimension dimension);

/// "MIN:MAX:N" with N ≥ 2 and MIN < MAX, or a single quantity (N = 1).
SweepAxis parseRange(std::string_view option, std::string_view text, Dimension dimension);

}  // namespace steercal::cli

#include "steercal/quantity.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <vector>

namespace steercal::cli {
namespace {

// Values are divided by `per_si`, as the vehicle reader converts mm, so that 74.5mm on the
// command line and 74.5 in a millimetre file give the same double.
struct Unit {
  std::string_view suffix;
  Dimension dimension;
  double per_si;
};
constexpr Unit kUnits[] = {{"mm", Dimension::Length, 1000.0},
                           {"m", Dimension::Length, 1.0},
                           {"deg", Dimension::Angle, 180.0 / std::numbers::pi},
                           {"rad", Dimension::Angle, 1.0}};

std::string expected(Dimension dimension) {
  return dimension == Dimension::Length
             ? "a length: a number in metres, or with a unit mm or m"
             : "an angle: a number in radians, or with a unit deg or rad";
}

[[noreturn]] void fail(std::string_view option, std::string_view text, const std::string& why) {
  throw QuantityError(std::string(option) + " '" + std::string(text) + "': " + why);
}

}  // namespace

double parseQuantity(std::string_view option, std::string_view text, Dimension dimension) {
  double value = 0.0;
  const char* first = text.data();
  const char* last = text.data() + text.size();
  if (first != last && *first == '+') ++first;
  const auto [end, error] = std::from_chars(first, last, value);
  if (error != std::errc() || end == first) fail(option, text, "expected " + expected(dimension));
  const std::string_view suffix(end, static_cast<std::size_t>(last - end));
  double per_si = 1.0;
  if (!suffix.empty()) {
    const Unit* unit = nullptr;
    for (const Unit& u : kUnits)
      if (u.suffix == suffix) unit = &u;
    if (unit == nullptr)
      fail(option, text,
           "unknown unit '" + std::string(suffix) + "'; expected " + expected(dimension));
    if (unit->dimension != dimension)
      fail(option, text,
           "unit '" + std::string(suffix) + "' is the wrong kind; expected " + expected(dimension));
    per_si = unit->per_si;
  }
  if (!std::isfinite(value)) fail(option, text, "expected a finite number");
  return value / per_si;
}

SweepAxis parseRange(std::string_view option, std::string_view text, Dimension dimension) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (std::size_t colon; (colon = text.find(':', start)) != std::string_view::npos;
       start = colon + 1)
    parts.push_back(text.substr(start, colon - start));
  parts.push_back(text.substr(start));
  SweepAxis axis;
  if (parts.size() == 1) {
    axis.min = axis.max = parseQuantity(option, text, dimension);
    return axis;
  }
  if (parts.size() != 3) fail(option, text, "expected MIN:MAX:N or a single value");
  axis.min = parseQuantity(option, parts[0], dimension);
  axis.max = parseQuantity(option, parts[1], dimension);
  const auto [end, error] =
      std::from_chars(parts[2].data(), parts[2].data() + parts[2].size(), axis.count);
  if (error != std::errc() || end != parts[2].data() + parts[2].size() || axis.count < 2)
    fail(option, text,
         "N must be a whole number of at least 2, got '" + std::string(parts[2]) + "'");
  if (!(axis.min < axis.max)) fail(option, text, "MIN must be less than MAX");
  return axis;
}

}  // namespace steercal::cli

// steercal corner: the characteristics of both front wheels at one pose.

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "steercal/commands.hpp"
#include "steercal/common/units.hpp"
#include "steercal/kinematics/sweep.hpp"
#include "steercal/kinematics/vehicle_file.hpp"
#include "steercal/quantity.hpp"

namespace steercal::cli {
namespace {

struct CornerArguments {
  std::string vehicle;
  std::string rack = "0";
  std::string height = "0";
  std::string roll = "0";
  bool json = false;
};

struct DisplayRow {
  const char* label;
  const char* unit;
  double scale;  // from SI to the display unit
};

// Display rows follow the order of sweepValueColumns().
constexpr DisplayRow kDisplay[kSweepValueCount] = {
    {"steer angle delta, chassis", "deg", kDegreesPerRadian},
    {"camber gamma, chassis", "deg", kDegreesPerRadian},
    {"steer angle delta, road", "deg", kDegreesPerRadian},
    {"camber gamma, road", "deg", kDegreesPerRadian},
    {"toe (toe-in +)", "deg", kDegreesPerRadian},
    {"caster", "deg", kDegreesPerRadian},
    {"kingpin inclination", "deg", kDegreesPerRadian},
    {"scrub radius", "mm", 1e3},
    {"mechanical trail", "mm", 1e3},
    {"wheel centre x", "mm", 1e3},
    {"wheel centre y", "mm", 1e3},
    {"wheel centre z", "mm", 1e3},
    {"wheel-centre travel", "mm", 1e3},
    {"d delta / d r", "deg/mm", kDegreesPerRadian * 1e-3},
    {"d delta / d z", "deg/mm", kDegreesPerRadian * 1e-3},
    {"d gamma / d r", "deg/mm", kDegreesPerRadian * 1e-3},
    {"d gamma / d z", "deg/mm", kDegreesPerRadian * 1e-3},
    {"d delta_road / d r", "deg/mm", kDegreesPerRadian * 1e-3},
    {"d delta_road / d z", "deg/mm", kDegreesPerRadian * 1e-3},
    {"d gamma_road / d r", "deg/mm", kDegreesPerRadian * 1e-3},
    {"d gamma_road / d z", "deg/mm", kDegreesPerRadian * 1e-3},
};

void printTable(const CornerArguments& args, const VehicleSpec& spec, const SweepResult& result) {
  const SweepPoint& left = result.at(Side::Left, 0, 0, 0);
  const SweepPoint& right = result.at(Side::Right, 0, 0, 0);
  fmt::print("vehicle  {} ({})\n", args.vehicle.c_str(), spec.name.c_str());
  fmt::print("pose     r = {:.3f} mm, z = {:.3f} mm, phi = {:.3f} deg\n\n", left.rack * 1e3,
             left.height * 1e3, left.roll * kDegreesPerRadian);
  fmt::print("{:<30} {:<7} {:>12} {:>12}\n", "", "unit", "left", "right");
  fmt::print("{:<30} {:<7} {:>12} {:>12}\n", "status", "",
             std::string(statusWord(left.status)).c_str(),
             std::string(statusWord(right.status)).c_str());
  const auto lv = sweepPointValues(left), rv = sweepPointValues(right);
  for (std::size_t i = 0; i < kSweepValueCount; ++i) {
    fmt::print("{:<30} {:<7}", kDisplay[i].label, kDisplay[i].unit);
    for (const auto* p : {&left, &right}) {
      const double v = (p == &left ? lv : rv)[i];
      // + 0.0 after rounding to the shown digits: no "-0.0000" for a rounding error.
      if (p->status == PoseStatus::Ok)
        fmt::print(" {:>12.4f}", std::round(v * kDisplay[i].scale * 1e4) / 1e4 + 0.0);
      else
        fmt::print(" {:>12}", "-");
    }
    fmt::print("\n");
  }
  for (const auto* p : {&left, &right})
    if (!p->reason.empty())
      fmt::print("\n{} wheel: {}\n", std::string(sideName(p->side)).c_str(), p->reason.c_str());
}

void printJson(const CornerArguments& args, const std::string& sha, const SweepResult& result) {
  nlohmann::json doc;
  doc["vehicle"] = {{"file", args.vehicle}, {"sha256", sha}};
  const SweepPoint& first = result.points.front();
  doc["pose"] = {{"r_m", first.rack}, {"z_m", first.height}, {"phi_rad", first.roll}};
  for (Side side : kBothSides) {
    const SweepPoint& p = result.at(side, 0, 0, 0);
    nlohmann::json wheel = {{"status", statusWord(p.status)}};
    if (p.status == PoseStatus::Ok) {
      const auto values = sweepPointValues(p);
      for (std::size_t i = 0; i < kSweepValueCount; ++i)
        wheel[std::string(sweepValueColumns()[i])] = values[i];
    } else {
      wheel["reason"] = p.reason;
    }
    doc["wheels"][std::string(sideName(side))] = wheel;
  }
  std::cout << doc.dump(2) << '\n';
}

}  // namespace

void addCornerCommand(CLI::App& app) {
  auto* command = app.add_subcommand("corner", "Characteristics of both front wheels at one pose");
  auto args = std::make_shared<CornerArguments>();
  command->add_option("--vehicle", args->vehicle, "Vehicle file (YAML)")->required();
  command->add_option("--rack", args->rack, "Rack displacement r, +left (m, or with mm)")
      ->required();
  command
      ->add_option("--height", args->height,
                   "Wheel height z: LCA_U vertical travel, +bump (m, or with mm)")
      ->required();
  command->add_option("--roll", args->roll,
                      "Chassis roll phi for road-frame angles (rad, or with deg)");
  command->add_flag("--json", args->json, "Print SI values as JSON");
  command->callback([args] {
    const double rack = parseQuantity("--rack", args->rack, Dimension::Length);
    const double height = parseQuantity("--height", args->height, Dimension::Length);
    const double roll = parseQuantity("--roll", args->roll, Dimension::Angle);
    if (!(std::abs(roll) <= 45.0 * kRadiansPerDegree))
      throw CommandError(fmt::format(
          "--roll {}: got {:g} rad; expected at most 45 deg (0.785 rad) either way: a car "
          "rolls a few degrees, and at 45 deg it is falling over",
          args->roll, roll));
    const LoadedVehicle vehicle = loadVehicleFileWithDigest(args->vehicle);
    const SweepGrid grid{{rack, rack, 1}, {height, height, 1}, {roll, roll, 1}};
    const SweepResult result = runSweep(vehicle.spec, grid);
    if (args->json)
      printJson(*args, vehicle.sha256, result);
    else
      printTable(*args, vehicle.spec, result);
    if (result.okCount() != result.points.size())
      throw CommandError("the pose cannot be assembled on every wheel (see the reasons above)");
  });
}

}  // namespace steercal::cli

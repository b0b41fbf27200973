// Model 4k (docs/vehicle-models.md): Model 4's coordinates, with each front wheel carrier driven
// along the double wishbone's own path, fitted as functions of (z, r). Untuned, it must follow
// Model 1 within 1% RMS of peak on every channel, on every bundled maneuver and car; and its
// fits must reproduce the kinematics within 0.05 mm and 0.005° RMS over the whole travel.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

#include "steercal/common/units.hpp"
#include "steercal/dynamics/vehicle/simulation.hpp"
#include "vehicle_fixtures.hpp"

namespace steercal::dynamics {
namespace {

using steercal::testing::channelError;

const std::string kVehicles = STEERCAL_SOURCE_DIR "/data/vehicles/";

const VehicleSpec& car(const std::string& name) {
  static const VehicleSpec reference = loadVehicleFile(kVehicles + "reference.yaml"),
                           compact = loadVehicleFile(kVehicles + "compact.yaml");
  return name == "reference" ? reference : compact;
}

/// The points halfway between the grid's values on each axis: the fits never saw them.
SweepGrid midpointsOf(const SweepGrid& grid) {
  auto between = [](const SweepAxis& a) {
    const double half = 0.5 * (a.max - a.min) / (a.count - 1);
    return SweepAxis{a.min + half, a.max - half, a.count - 1};
  };
  return {between(grid.rack), between(grid.height), grid.roll};
}

/// The held-out points of target `target`, each at the centre of a cell of `grid_sweep`,
/// split by whether the cell is at least one cell from any pose that could not be assembled.
/// There the tie rod is at the end of its reach, and δ(r) has a square-root singularity
/// beside it that no smooth function follows (docs/fit.md, "Beside a pose beyond reach").
struct HeldOut {
  std::vector<fit::FitSample> clear, beside_unreachable;
};

HeldOut heldOutSamples(const SweepResult& grid_sweep, const SweepResult& held_out, Side side,
                       fit::Target target) {
  const SweepGrid& g = grid_sweep.grid;
  const auto ok = [&](int ir, int iz) {
    return ir < 0 || iz < 0 || ir >= g.rack.count || iz >= g.height.count ||
           grid_sweep.at(side, ir, iz, 0).status == PoseStatus::Ok;
  };
  HeldOut out;
  for (int ir = 0; ir < held_out.grid.rack.count; ++ir)
    for (int iz = 0; iz < held_out.grid.height.count; ++iz) {
      const SweepPoint& p = held_out.at(side, ir, iz, 0);
      if (p.status != PoseStatus::Ok) continue;
      bool clear = true;  // the cell's corners and those of its neighbours assembled
      for (int dr = -1; dr <= 2; ++dr)
        for (int dz = -1; dz <= 2; ++dz) clear = clear && ok(ir + dr, iz + dz);
      (clear ? out.clear : out.beside_unreachable)
          .push_back({p.height, p.rack, 0.0, fit::sampleValue(p, target, fit::Frame::Chassis)});
    }
  return out;
}

// The fits over the whole rack travel and ±80 mm of wheel travel, checked between the
// samples they were fitted to. Global polynomials of degree 8 miss there: 0.05° RMS of δ on
// the compact car, 0.38° at the end of its travel (docs/fit.md, "bspline").
TEST(Model4k, FitsReproduceTheKinematicsBetweenTheirSamples) {
  const fit::Target targets[5] = {fit::Target::Delta, fit::Target::Gamma, fit::Target::WheelCentreX,
                                  fit::Target::WheelCentreY, fit::Target::WheelCentreZ};
  for (const char* name : {"reference", "compact"}) {
    const SweepGrid grid = steercal::testing::kinematicGrid(car(name));
    const SweepResult fitted_on = runSweep(car(name), grid);
    const SweepResult held_out = runSweep(car(name), midpointsOf(grid));
    for (Side side : kBothSides) {
      const auto samples = steercal::testing::kinematicSamples(fitted_on, side);
      for (std::size_t k = 0; k < samples.size(); ++k) {
        const fit::FitResult r =
            fit::fitSteeringFunction(samples[k], steercal::testing::kinematicFitOptions());
        const HeldOut checks = heldOutSamples(fitted_on, held_out, side, targets[k]);
        // Where the function says it holds (SteeringFunction::covers): its sampled cells.
        std::vector<fit::FitSample> covered;
        for (const auto& group : {checks.clear, checks.beside_unreachable})
          for (const fit::FitSample& s : group)
            if (r.function.covers(s.z, s.r, 0.0, 0.0)) covered.push_back(s);
        const fit::FitStatistics valid = fit::statisticsOf(r.function, covered);
        const fit::FitStatistics between = fit::statisticsOf(r.function, checks.clear);
        const fit::FitStatistics beside = fit::statisticsOf(r.function, checks.beside_unreachable);
        const bool angle = k < 2;
        const double unit = angle ? kRadiansPerDegree : 1e-3;
        fmt::print(
            "{} {} {}: RMS {:.2g} {} over the {} samples; between them, {:.2g} over {} cell "
            "centres, largest {:.2g} at z = {:.3f} m, r = {:.4f} m; beside poses beyond reach "
            "{:.2g} over {}, largest {:.2g}; where covers() holds {:.2g} over {}\n",
            name, sideName(side), steercal::testing::kKinematicTargets[k], r.statistics.rms / unit,
            angle ? "deg" : "mm", r.statistics.samples, between.rms / unit, between.samples,
            between.max_abs / unit, between.max_z, between.max_r, beside.rms / unit, beside.samples,
            beside.max_abs / unit, valid.rms / unit, valid.samples);
        // The target holds over the validity range the function declares.
        EXPECT_GT(valid.samples, 700u);
        EXPECT_LT(valid.rms / unit, angle ? 0.005 : 0.05)
            << name << " " << sideName(side) << " " << k;
        // None of the held-out poses beside one beyond reach is inside it.
        for (const fit::FitSample& s : checks.beside_unreachable)
          EXPECT_FALSE(r.function.covers(s.z, s.r, 0.0, 0.0))
              << name << " z " << s.z << " r " << s.r;
      }
    }
  }
}

// The steering drive's force on the rack too: in Model 4k it comes out of Kane's equations
// through the wheel carriers' Jacobian in r, in Model 1 through the tie rods.
const char* const kAllChannels[] = {"ay_mps2",  "yaw_rate_radps", "roll_rate_radps",
                                    "roll_rad", "sideslip_rad",   "rack_force_n"};

TEST(Model4k, UntunedFollowsModel1WithinOnePercentOnEveryManeuverAndCar) {
  SimulationOptions options;
  options.dt = 2e-3;
  options.output_interval = 0.01;
  for (const char* name : {"reference", "compact"}) {
    const auto functions = steercal::testing::fittedKinematicSet(
        car(name), steercal::testing::kinematicGrid(car(name)));
    for (const char* file :
         {"step-steer-100kph.yaml", "ramp-steer-100kph.yaml", "sine-steer-80kph.yaml"}) {
      const Maneuver m = loadManeuverFile(steercal::testing::kManeuvers + file);
      const SimulationResult m1 = simulate(car(name), VehicleModelKind::Model1, m, options);
      const SimulationResult m4k =
          simulate(car(name), VehicleModelKind::Model4k, m, options, functions);
      EXPECT_EQ(m4k.warning_count, 0) << name << ", " << file;
      for (const char* channel : kAllChannels) {
        const double e = channelError(m4k.column(channel), m1.column(channel)).relative();
        fmt::print("{}, {}: Model 4k vs 1, {} RMS error {:.3f}% of peak\n", name, file, channel,
                   100 * e);
        EXPECT_LT(e, 0.01) << name << ", " << file << ", " << channel;
      }
    }
  }
}

}  // namespace
}  // namespace steercal::dynamics

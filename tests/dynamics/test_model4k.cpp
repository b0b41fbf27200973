// Model 4k (docs/vehicle-models.md): Model 4's coordinates, with each front wheel carrier driven
// along the double wishbone's own path, fitted as functions of (z, r). Untuned, it must follow
// Model 1 within 1% RMS of peak on every channel, on every bundled maneuver and car; and its
// fits must reproduce the kinematics within 0.05 mm and 0.005°.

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

// ±30 mm of rack (about 18° of steer, four times what the maneuvers at 80 and 100 km/h use)
// and ±80 mm of wheel travel. Over the rack's full travel (±74.5 mm) the polynomials of
// degree 8 miss the targets: 0.016° RMS of δ on the reference car and 0.05° on the compact
// one, 0.38° at the end of its travel, and Model 4k then strays by up to 1.0% from Model 1
// on the compact car's sine steer (docs/vehicle-models.md, Model 4k).
constexpr SweepAxis kRack{-0.03, 0.03, 13}, kHeight{-0.08, 0.08, 17};

const VehicleSpec& car(const std::string& name) {
  static const VehicleSpec reference = loadVehicleFile(kVehicles + "reference.yaml"),
                           compact = loadVehicleFile(kVehicles + "compact.yaml");
  return name == "reference" ? reference : compact;
}

TEST(Model4k, FitsReproduceTheKinematicsOverTheirValidityRange) {
  for (const char* name : {"reference", "compact"}) {
    const SweepResult sweep = runSweep(car(name), {kRack, kHeight, {0.0, 0.0, 1}});
    for (Side side : kBothSides) {
      const auto samples = steercal::testing::kinematicSamples(sweep, side);
      for (std::size_t k = 0; k < samples.size(); ++k) {
        const fit::FitResult r =
            fit::fitSteeringFunction(samples[k], steercal::testing::kinematicFitOptions());
        const bool angle = k < 2;
        const double rms = r.statistics.rms / (angle ? kRadiansPerDegree : 1e-3);
        fmt::print(
            "{} {} {}: RMS {:.2g} {} over {} samples, largest {:.2g} at z = {:.3f} m, "
            "r = {:.4f} m\n",
            name, sideName(side), steercal::testing::kKinematicTargets[k], rms,
            angle ? "deg" : "mm", r.statistics.samples,
            r.statistics.max_abs / (angle ? kRadiansPerDegree : 1e-3), r.statistics.max_z,
            r.statistics.max_r);
        EXPECT_LT(rms, angle ? 0.005 : 0.05) << name << " " << sideName(side) << " " << k;
      }
    }
  }
}

const char* const kAllChannels[] = {"ay_mps2", "yaw_rate_radps", "roll_rate_radps", "roll_rad",
                                    "sideslip_rad"};

TEST(Model4k, UntunedFollowsModel1WithinOnePercentOnEveryManeuverAndCar) {
  SimulationOptions options;
  options.dt = 2e-3;
  options.output_interval = 0.01;
  for (const char* name : {"reference", "compact"}) {
    const auto functions = steercal::testing::fittedKinematicSet(car(name), kRack, kHeight);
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

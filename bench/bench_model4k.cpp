// Model 4k's right-hand side against Model 4's, on the reference car's step steer at 100 km/h
// (docs/performance.md, "Model 4k"):
//
//   build/bench/bench_model4k [repeats]
//
// Microseconds per right-hand side as a simulation calls it: RK4 at 1 ms over the first
// second, divided by the right-hand-side calls, the two models taking turns so that the
// machine's drift falls on both alike. Model 4 runs the eq. 20 functions of the tests'
// fixture, Model 4k its five bspline functions of (z, r) per wheel, fitted as the pipeline
// fits them, over the whole rack travel.

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <vector>

#include "bench_support.hpp"
#include "steercal/dynamics/vehicle/simulation.hpp"
#include "vehicle_fixtures.hpp"

using namespace steercal;
using namespace steercal::dynamics;

namespace {

/// One RK4 second at 1 ms: the seconds per right-hand side.
double secondsPerRightHandSide(
    const VehicleSpec& spec, VehicleModelKind kind, const Maneuver& maneuver,
    const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& functions) {
  SimulationOptions options;
  options.integrator = IntegratorKind::RungeKutta4;
  options.dt = 0.001;
  VehicleRun run(spec, kind, maneuver, options, functions);
  const auto start = std::chrono::steady_clock::now();
  while (run.state().t < 1.0 - 1e-12) run.advance(1.0);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return elapsed / static_cast<double>(run.statistics().rhs_calls);
}

int run(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 15;
  const VehicleSpec& spec = testing::referenceCar();
  const Maneuver maneuver = testing::referenceManeuver();
  const auto eq20 = testing::fittedEq20(spec);
  const auto path = testing::fittedKinematicSet(spec, testing::kinematicGrid(spec));
  std::vector<double> model4, model4k;
  for (int k = 0; k < repeats; ++k) {
    model4.push_back(secondsPerRightHandSide(spec, VehicleModelKind::Model4, maneuver, eq20));
    model4k.push_back(secondsPerRightHandSide(spec, VehicleModelKind::Model4k, maneuver, path));
  }
  const auto median = [repeats](const std::vector<double>& samples) {
    return medianOf(repeats, [&samples, k = std::size_t{0}]() mutable { return samples[k++]; });
  };
  const double m4 = median(model4), m4k = median(model4k);
  fmt::print("{}\n", bench::machineDescription());
  fmt::print(
      "right-hand side, RK4 at 1 ms, median of {}: Model 4 {:.2f} µs, Model 4k {:.2f} µs, "
      "ratio 4k/4 {:.2f}\n",
      repeats, 1e6 * m4, 1e6 * m4k, m4k / m4);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return bench::runBenchmark(argc, argv, run);
}

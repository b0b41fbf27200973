// Kinematic sweep throughput on one thread over the demo grid (target in docs/performance.md: at
// least 500,000 solved corner poses per second, warm-started Newton).
//
//   build/bench/bench_corner [vehicle.yaml] [repeats]
//
// Reports medians of: warm-started solves in double (the target), the full sweep as the
// `sweep` command runs it (Jets for exact derivatives, characteristics at every roll), and
// as the in-run baseline, cold solves that restart from the design position every time.

#include <ceres/jet.h>
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numbers>
#include <string>

#include "bench_support.hpp"
#include "steercal/kinematics/sweep.hpp"
#include "steercal/kinematics/vehicle_file.hpp"

using namespace steercal;

int run(int argc, char** argv) {
  const std::string vehicle =
      argc > 1 ? argv[1] : STEERCAL_SOURCE_DIR "/data/vehicles/reference.yaml";
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 15;
  const VehicleSpec spec = loadVehicleFile(vehicle);
  const SweepGrid grid = bench::demoGrid(spec);
  const std::size_t poses = 2 * static_cast<std::size_t>(grid.rack.count * grid.height.count);

  const CornerGeometry left = makeCornerGeometry(spec, Side::Left);
  const CornerGeometry right = makeCornerGeometry(spec, Side::Right);
  std::size_t failures = 0, iterations = 0;
  auto solveGrid = [&](bool warm) {
    failures = 0;
    iterations = 0;
    for (const CornerGeometry* g : {&left, &right}) {
      CornerSolver solver(*g);
      for (int iz = 0; iz < grid.height.count; ++iz) {
        for (int k = 0; k < grid.rack.count; ++k) {
          const int ir = iz % 2 == 0 ? k : grid.rack.count - 1 - k;
          if (!warm) solver.resetToDesign();
          const CornerPose<double> pose = solver.solve(grid.rack.value(ir), grid.height.value(iz));
          failures += pose.ok() ? 0 : 1;
          iterations += static_cast<std::size_t>(pose.newton_iterations);
          bench::keep(pose.spin_axis);
        }
      }
    }
  };
  const double warm = bench::medianSeconds(repeats, [&] { solveGrid(true); });
  const std::size_t warm_failures = failures;
  const double warm_iterations = static_cast<double>(iterations) / static_cast<double>(poses);
  const double cold = bench::medianSeconds(repeats, [&] { solveGrid(false); });
  const double cold_iterations = static_cast<double>(iterations) / static_cast<double>(poses);
  const double sweep = bench::medianSeconds(repeats, [&] { bench::keep(runSweep(spec, grid)); });

  fmt::print("bench_corner: Model 1 front-corner kinematics, one thread\n");
  fmt::print("machine : {}\n", bench::machineDescription().c_str());
  fmt::print("vehicle : {}\n", vehicle.c_str());
  fmt::print(
      "grid    : r {} x z {} x phi {}, both sides = {} (r, z) poses, {} table rows; {} repeats, "
      "medians\n",
      grid.rack.count, grid.height.count, grid.roll.count, poses, 2 * grid.poseCount(), repeats);
  fmt::print(
      "poses that did not assemble: {}; Newton iterations per pose: warm {:.2f}, cold {:.2f}\n\n",
      warm_failures, warm_iterations, cold_iterations);
  fmt::print("{:<52} {:>12} {:>14}\n", "case", "median [ms]", "poses/s");
  fmt::print("{:<52} {:>12.3f} {:>14.0f}\n", "warm-started solve, double (target >= 500000)",
             warm * 1e3, static_cast<double>(poses) / warm);
  fmt::print("{:<52} {:>12.3f} {:>14.0f}\n", "baseline: cold solve from design, double", cold * 1e3,
             static_cast<double>(poses) / cold);
  fmt::print("{:<52} {:>12.3f} {:>14.0f}\n", "full sweep: Jet derivatives + 11 roll evaluations",
             sweep * 1e3, static_cast<double>(poses) / sweep);
  fmt::print("\nratios: warm / cold speed-up {:.2f}x; full sweep costs {:.2f}x a warm solve\n",
             cold / warm, sweep / warm);
  return warm_failures == 0 ? 0 : 1;
}

int main(int argc, char** argv) {
  return bench::runBenchmark(argc, argv, run);
}

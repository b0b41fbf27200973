// Fitting and evaluating steering functions (target in docs/performance.md: the 21-coefficient eq.
// 20 fit on a 41 × 21 × 11 grid in under 50 ms; issue 3: 50 ns per value + gradient).
//
//   build/bench/bench_fit [vehicle.yaml] [repeats]
//
// The fit is timed with Ceres (what steercal fit runs) and, as the in-run baseline, with a
// direct column-pivoting QR solve of the same least-squares problem (Eigen). Evaluation is
// timed over a fixed set of random points inside the validity range.

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numbers>
#include <random>
#include <string>

#include "bench_support.hpp"
#include "steercal/fit/fit.hpp"
#include "steercal/kinematics/vehicle_file.hpp"

using namespace steercal;
using namespace steercal::fit;

int run(int argc, char** argv) {
  const std::string vehicle =
      argc > 1 ? argv[1] : STEERCAL_SOURCE_DIR "/data/vehicles/reference.yaml";
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 21;
  const VehicleSpec spec = loadVehicleFile(vehicle);
  const double deg = std::numbers::pi / 180.0;
  const SweepGrid grid = bench::demoGrid(spec);
  const SweepResult sweep = runSweep(spec, grid);
  const std::vector<FitSample> samples =
      samplesFromSweep(sweep, Side::Left, Target::Delta, Frame::Road);

  fmt::print("bench_fit: steering-function fit and evaluation, one thread\n");
  fmt::print("machine : {}\n", bench::machineDescription().c_str());
  fmt::print("data    : left delta, road frame, {} samples (41 x 21 x 11); {} repeats, medians\n\n",
             samples.size(), repeats);
  fmt::print("{:<44} {:>12} {:>12}\n", "fit", "median [ms]", "vs QR");
  struct FitCase {
    const char* name;
    FitOptions options;
  };
  FitOptions eq20, eq20_r3, eq19;
  eq20_r3.degrees.r = 3;
  eq19.form = Form::Eq19;
  const std::vector<FitSample> zero_roll =
      samplesFromSweep(sweep, Side::Left, Target::Delta, Frame::Road, true);
  for (const auto& [name, options, data] :
       {std::tuple{"eq20, 21 coefficients (target < 50 ms)", eq20, &samples},
        {"eq20, degree 3 in r, 39 coefficients", eq20_r3, &samples},
        {"eq19, 7 coefficients, phi = 0 rows", eq19, &zero_roll}}) {
    const double ceres =
        bench::medianSeconds(repeats, [&] { bench::keep(fitSteeringFunction(*data, options)); });
    const double qr =
        bench::medianSeconds(repeats, [&] { bench::keep(leastSquaresByQr(*data, options)); });
    fmt::print("{:<44} {:>12.3f} {:>11.2f}x\n", name, ceres * 1e3, ceres / qr);
    fmt::print("{:<44} {:>12.3f}\n", "  baseline: Eigen column-pivoting QR", qr * 1e3);
  }

  fmt::print("\n{:<44} {:>12}\n", "evaluation (value + gradient)", "median [ns]");
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uz(-0.08, 0.08), ur(-0.0745, 0.0745),
      uphi(-6 * deg, 6 * deg);
  constexpr int kPoints = 4096;
  std::vector<std::array<double, 3>> points(kPoints);
  for (auto& p : points) p = {uz(rng), ur(rng), uphi(rng)};
  FitOptions eq19_corrected = eq19;
  for (const auto& [name, options, data] :
       {std::tuple{"eq20, 21 coefficients (target <= 50 ns)", eq20, &samples},
        {"eq20, degree 3 in r", eq20_r3, &samples},
        {"eq19 with C_r(V) correction", eq19_corrected, &zero_roll}}) {
    SteeringFunction f = fitSteeringFunction(*data, options).function;
    if (f.form() == Form::Eq19) f.correction().c = {0.1, 0.01, 1e-4, 1e-6};
    constexpr int kSweeps = 50;
    const double seconds = bench::medianSeconds(repeats, [&] {
      double sum = 0.0;
      for (int s = 0; s < kSweeps; ++s)
        for (const auto& p : points) {
          const ValueAndGradient g = f.evaluate(p[0], p[1], p[2], 25.0);
          sum += g.value + g.d_dz + g.d_dr + g.d_dphi;
        }
      bench::keep(sum);
    });
    fmt::print("{:<44} {:>12.1f}\n", name, seconds / (kSweeps * kPoints) * 1e9);
  }
  return 0;
}

int main(int argc, char** argv) {
  return bench::runBenchmark(argc, argv, run);
}

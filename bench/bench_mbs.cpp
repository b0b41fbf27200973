// The multibody core against Simbody on the same mechanism (issue 4): the reference car's
// double-wishbone corner with its spring and gravity (5 coordinates, 4 constraints).
//
//   build/bench/bench_mbs [repeats]
//
// Microseconds per right-hand-side evaluation and per integration step, ours and
// Simbody's, side by side in one run. Ours: embedding (Newton for q_d, q̇_d, Kane, reduced
// Cholesky) and classical RK4 at 1 ms. Simbody: realize(Acceleration) after a state change,
// and its Runge–Kutta–Merson integrator held at a fixed 1 ms step (it has no classical RK4).

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <exception>

#include "bench_support.hpp"
#include "quarter_car.hpp"
#include "simbody_corner.hpp"
#include "steercal/dynamics/mbs/integrators.hpp"
#include "steercal/kinematics/vehicle_file.hpp"

using namespace steercal;
using namespace steercal::dynamics;

int run(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 15;
  const VehicleSpec spec = loadVehicleFile(STEERCAL_SOURCE_DIR "/data/vehicles/reference.yaml");
  const QuarterCar car(spec);
  Embedding<double> ours(car.model, {0});
  ours.addForceElement(car.spring<double>());
  Eigen::VectorXd q(1), u(1);
  q << 0.05;
  u << 0.3;
  ours.accelerations(q, u, 0.0);
  SimbodyCorner peer(car, spec);
  peer.setState(ours);

  constexpr int kCalls = 2000;
  const double ours_rhs = bench::medianSeconds(repeats,
                                               [&] {
                                                 for (int k = 0; k < kCalls; ++k) {
                                                   u[0] = 0.3 + 1e-6 * k;
                                                   bench::keep(ours.accelerations(q, u, 0.0));
                                                 }
                                               }) /
                          kCalls;
  const double peer_rhs =
      bench::medianSeconds(repeats,
                           [&] {
                             for (int k = 0; k < kCalls; ++k) {
                               peer.lca.setOneU(
                                   peer.state, 0,
                                   0.3 + 1e-6 * k);  // invalidates the velocity stage onwards
                               peer.system.realize(peer.state, SimTK::Stage::Acceleration);
                               bench::keep(peer.lca.getOneUDot(peer.state, 0));
                             }
                           }) /
      kCalls;

  constexpr int kSteps = 1000;  // 1 s at 1 ms
  IntegratorStatistics stats;
  StepWorkspace workspace;
  const double ours_step =
      bench::medianSeconds(repeats,
                           [&] {
                             IntegrationState s{0.0, q, u};
                             for (int k = 0; k < kSteps; ++k)
                               step(ours, s, 1e-3, FixedStepMethod::RungeKutta4, stats, workspace);
                             bench::keep(s.q);
                           }) /
      kSteps;
  const double peer_step =
      bench::medianSeconds(repeats,
                           [&] {
                             SimTK::RungeKuttaMersonIntegrator integrator(peer.system);
                             integrator.setFixedStepSize(1e-3);
                             integrator.setConstraintTolerance(1e-10);
                             SimTK::TimeStepper stepper(peer.system, integrator);
                             peer.setState(ours);
                             stepper.initialize(peer.state);
                             stepper.stepTo(1.0);
                             bench::keep(integrator.getState().getTime());
                           }) /
      kSteps;

  fmt::print(
      "bench_mbs: double-wishbone corner (5 coordinates, 4 constraint equations, 1 DOF), one "
      "thread\n");
  fmt::print("machine : {}\n", bench::machineDescription().c_str());
  fmt::print("{} repeats, medians\n\n", repeats);
  fmt::print("{:<46} {:>12} {:>12} {:>10}\n", "", "ours [us]", "Simbody [us]", "ratio");
  fmt::print("{:<46} {:>12.3f} {:>12.3f} {:>9.2f}x\n", "right-hand side (accelerations)",
             ours_rhs * 1e6, peer_rhs * 1e6, peer_rhs / ours_rhs);
  fmt::print("{:<46} {:>12.3f} {:>12.3f} {:>9.2f}x\n", "step at 1 ms (ours RK4, Simbody RK-Merson)",
             ours_step * 1e6, peer_step * 1e6, peer_step / ours_step);
  fmt::print("\nratio = Simbody time / our time (above 1: ours is faster)\n");
  return 0;
}

int main(int argc, char** argv) {
  return bench::runBenchmark(argc, argv, run);
}

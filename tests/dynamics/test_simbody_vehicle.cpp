// Fig. 2 of the paper (DESIGN §8): our Model 1 against an independent general-purpose
// multibody code on the reference maneuver. The paper used DADS; the peer here is Simbody,
// with the same tyre law (dynamics/peer/simbody_model1.hpp). Under 1% RMS error, relative
// to the channel's peak, on lateral acceleration, yaw rate and roll rate.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "steercal/dynamics/peer/simbody_model1.hpp"
#include "steercal/dynamics/vehicle/vehicle_forces.hpp"
#include "vehicle_fixtures.hpp"

namespace steercal::dynamics {
namespace {

using steercal::testing::channelError;
using steercal::testing::referenceCar;
using steercal::testing::referenceManeuver;

TEST(SimbodyVehicle, InitialStateIsOurs) {
  const SimbodyModel1 peer(referenceCar(), referenceManeuver());
  const SimbodyModel1::FitReport& fit = peer.initialFit();
  std::printf("initial fit: body origins %.2g m, rotations %.2g, Simbody constraint errors %.2g (q), %.2g (u)\n",
              fit.position, fit.rotation, fit.constraint_position, fit.constraint_velocity);
  EXPECT_LT(fit.position, 1e-12);
  EXPECT_LT(fit.rotation, 1e-12);
  EXPECT_LT(fit.constraint_position, 1e-11);
  EXPECT_LT(fit.constraint_velocity, 1e-10);
}

TEST(SimbodyVehicle, Model1AgreesOnTheReferenceManeuver) {
  const VehicleSpec& spec = referenceCar();
  const Maneuver maneuver = referenceManeuver();
  SimulationOptions options;
  options.integrator = IntegratorKind::RungeKutta4;
  options.dt = 1e-3;
  options.output_interval = 0.01;
  const auto t0 = std::chrono::steady_clock::now();
  const SimulationResult ours = simulate(spec, VehicleModelKind::Model1, maneuver, options);
  const auto t1 = std::chrono::steady_clock::now();
  SimbodyModel1 model(spec, maneuver);
  const SimulationResult peer = model.simulate(1e-7, 0.01);
  const auto t2 = std::chrono::steady_clock::now();
  std::printf("ours (RK4, 1 ms): %.2f s; Simbody (RK Merson, accuracy 1e-7): %.2f s, %ld steps, %ld rejected\n",
              std::chrono::duration<double>(t1 - t0).count(), std::chrono::duration<double>(t2 - t1).count(),
              peer.statistics.steps, peer.statistics.rejected_steps);

  ASSERT_EQ(ours.columns, peer.columns);
  ASSERT_EQ(ours.rows.size(), peer.rows.size());
  const std::vector<double> t_ours = ours.column("t_s"), t_peer = peer.column("t_s");
  for (std::size_t i = 0; i < t_ours.size(); ++i) ASSERT_NEAR(t_ours[i], t_peer[i], 1e-9) << "sample " << i;

  std::printf("%-18s %12s %12s %10s\n", "channel", "RMS error", "peak", "RMS/peak");
  for (const std::string& channel : ours.columns) {
    if (channel == "t_s") continue;
    const auto e = channelError(ours.column(channel), peer.column(channel));
    std::printf("%-18s %12.4g %12.4g %9.4f%%\n", channel.c_str(), e.rms, e.peak, e.peak > 0.0 ? 100.0 * e.relative() : 0.0);
  }
  for (const char* channel : {"ay_mps2", "yaw_rate_radps", "roll_rate_radps"}) {
    const auto e = channelError(ours.column(channel), peer.column(channel));
    EXPECT_LT(e.relative(), 0.01) << channel << ": RMS error " << e.rms << " against a peak of " << e.peak;
  }
  // The maneuver must actually exercise the car (DESIGN §7: about 6 m/s² steady).
  const auto ay = peer.column("ay_mps2");
  EXPECT_GT(*std::max_element(ay.begin(), ay.end()), 4.0);
}

TEST(SimbodyVehicle, EvaluationTimes) {
  const VehicleSpec& spec = referenceCar();
  const Maneuver maneuver = referenceManeuver();
  SimbodyModel1 peer(spec, maneuver);
  const double simbody = peer.secondsPerEvaluation(300);

  // Ours: one right-hand side at the same initial state as simulate().
  const VehicleModel vehicle = buildVehicleModel(spec, VehicleModelKind::Model1, [&maneuver, &spec](double t, double& r, double& rd, double& rdd) {
    rackMotion(maneuver, spec.steering.rack_pinion_gain, t, r, rd, rdd);
  });
  const StaticEquilibrium equilibrium = solveStaticEquilibrium(spec, vehicle);
  const VehicleForces forces = makeVehicleForces(spec, vehicle, equilibrium.preloads);
  Embedding<double> system(vehicle.model, vehicle.independent);
  for (const auto& element : forces.elements) system.addForceElement(element);
  system.setCoordinates(equilibrium.q);
  const Eigen::VectorXd qi = equilibrium.q(vehicle.independent);
  Eigen::VectorXd qdi = Eigen::VectorXd::Zero(qi.size()), qdd;
  qdi[0] = maneuver.initial_speed;
  system.accelerations(qi, qdi, 0.0, qdd);
  std::vector<double> seconds;
  for (int k = 0; k < 300; ++k) {
    const auto start = std::chrono::steady_clock::now();
    system.accelerations(qi, qdi, 0.0, qdd);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::nth_element(seconds.begin(), seconds.begin() + 150, seconds.end());
  std::printf("one full dynamics evaluation of Model 1 (median of 300): Simbody %.1f us, ours %.1f us\n", 1e6 * simbody,
              1e6 * seconds[150]);
  EXPECT_GT(simbody, 0.0);
}

}  // namespace
}  // namespace steercal::dynamics
namespace steercal::dynamics {
TEST(SimbodyVehicleScratch, Diagnose) {
  const VehicleSpec& spec = steercal::testing::referenceCar();
  const Maneuver maneuver = steercal::testing::referenceManeuver();
  SimulationOptions options;
  options.integrator = IntegratorKind::RungeKutta4;
  options.dt = 1e-3;
  options.output_interval = 0.01;
  const SimulationResult rk4 = simulate(spec, VehicleModelKind::Model1, maneuver, options);
  options.integrator = IntegratorKind::Adaptive;
  options.adaptive.relative_tolerance = 1e-10; options.adaptive.absolute_tolerance = 1e-12;
  const SimulationResult ad = simulate(spec, VehicleModelKind::Model1, maneuver, options);
  SimbodyModel1 model(spec, maneuver);
  const SimulationResult p7 = model.simulate(1e-7, 0.01);
  const SimulationResult p9 = model.simulate(1e-9, 0.01);
  const SimulationResult pp = model.simulate(1e-9, 0.01, SimbodyModel1::RackKink::SimbodyProjection);
  auto cmp = [](const char* what, const SimulationResult& a, const SimulationResult& b) {
    std::printf("%s:", what);
    for (const char* c : {"ay_mps2", "yaw_rate_radps", "roll_rate_radps", "fy_fl_n"}) {
      const auto e = steercal::testing::channelError(a.column(c), b.column(c));
      std::printf("  %s %.3g%%", c, 100 * e.relative());
    }
    std::printf("\n");
  };
  cmp("rk4 vs adaptive(ours)", rk4, ad);
  cmp("simbody 1e-7 vs 1e-9", p7, p9);
  cmp("ours adaptive vs simbody 1e-9", ad, p9);
  cmp("ours rk4 vs simbody 1e-9", rk4, p9);
  cmp("simbody projection vs hold", pp, p9);
  cmp("ours adaptive vs simbody projection", ad, pp);
  for (const std::string& c : ad.columns) { const auto e = steercal::testing::channelError(ad.column(c), p9.column(c)); std::printf("%-16s %.3g %.3g%%\n", c.c_str(), e.rms, 100*e.relative()); }
  std::printf("stats ours adaptive steps %ld rejected %ld; simbody 1e-9 steps %ld\n", ad.statistics.steps, ad.statistics.rejected_steps, p9.statistics.steps);
}
}
namespace steercal::dynamics {
TEST(SimbodyVehicleScratch, AtRest) {
  const VehicleSpec& spec = steercal::testing::referenceCar();
  Maneuver m = steercal::testing::referenceManeuver();
  m.initial_speed = 0.0; m.steering.value = 0.0; m.duration = 1.0;
  SimbodyModel1 model(spec, m);
  const SimulationResult p = model.simulate(1e-9, 0.01);
  for (const char* c : {"ax_mps2", "ay_mps2", "roll_rad", "pitch_rad", "travel_fl_m", "travel_fr_m", "travel_rl_m", "travel_rr_m", "fz_fl_n", "fz_rl_n"}) {
    const auto v = p.column(c);
    double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
    std::printf("%-12s first %.3g  min %.3g max %.3g\n", c, v.front(), lo, hi);
  }
}
}

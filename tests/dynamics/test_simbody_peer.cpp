// Peer check (docs/validation.md, issue 4): the reference car's double-wishbone corner built in
// Simbody with the same bodies, joints, closing constraints and spring, against our
// embedded Kane formulation. Generalized accelerations at random states, and trajectories
// over 1 s.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <random>

#include "quarter_car.hpp"
#include "reference_car.hpp"
#include "simbody_corner.hpp"
#include "steercal/dynamics/mbs/integrators.hpp"

namespace steercal::dynamics {
namespace {

TEST(SimbodyPeer, GeneralizedAccelerationsAgreeAtRandomStates) {
  const VehicleSpec& spec = steercal::testing::referenceCar();
  const QuarterCar car(spec);
  Embedding<double> ours(car.model, {0});
  ours.addForceElement(car.spring<double>());
  SimbodyCorner peer(car, spec);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-0.15, 0.15), rate(-4.0, 4.0);
  double worst = 0.0;
  for (int trial = 0; trial < 6; ++trial) {
    const double q0 = angle(rng), u0 = rate(rng);
    Eigen::VectorXd qi(1), ui(1);
    qi << q0;
    ui << u0;
    const double ours_qdd = ours.accelerations(qi, ui, 0.0)[0];
    peer.setState(ours);
    // Simbody enforces the constraints itself; our state must already satisfy them.
    EXPECT_LT(peer.matter.getQErr(peer.state).normInf(), 1e-10);
    EXPECT_LT(peer.matter.getUErr(peer.state).normInf(), 1e-9);
    const double peer_qdd = peer.lca.getOneUDot(peer.state, 0);
    EXPECT_NEAR(ours_qdd, peer_qdd, 1e-8 * (1.0 + std::abs(peer_qdd)))
        << "q = " << q0 << ", u = " << u0;
    worst = std::max(worst, std::abs(ours_qdd - peer_qdd) / (1.0 + std::abs(peer_qdd)));
  }
  fmt::print("largest relative difference in the LCA's angular acceleration: {:.2g}\n", worst);
}

TEST(SimbodyPeer, TrajectoriesOverOneSecondAgree) {
  const VehicleSpec& spec = steercal::testing::referenceCar();
  const QuarterCar car(spec);
  Embedding<double> ours(car.model, {0});
  ours.addForceElement(car.spring<double>());
  Eigen::VectorXd qi(1), ui(1);
  qi << 0.08;
  ui << 0.0;
  ours.accelerations(qi, ui, 0.0);
  SimbodyCorner peer(car, spec);
  peer.setState(ours);

  IntegrationState state{0.0, qi, ui};
  IntegratorStatistics stats;
  AdaptiveOptions tight;
  tight.relative_tolerance = 1e-12;
  tight.absolute_tolerance = 1e-13;
  integrateAdaptive(ours, state, 1.0, tight, stats);

  SimTK::RungeKuttaMersonIntegrator integrator(peer.system);
  integrator.setAccuracy(1e-12);
  integrator.setConstraintTolerance(1e-13);
  SimTK::TimeStepper stepper(peer.system, integrator);
  stepper.initialize(peer.state);
  stepper.stepTo(1.0);
  const SimTK::State& end = integrator.getState();
  EXPECT_NEAR(state.q[0], peer.lca.getOneQ(end, 0), 1e-6);
  EXPECT_NEAR(state.qd[0], peer.lca.getOneU(end, 0), 1e-5);
  fmt::print("LCA angle at 1 s: ours {:.12f}, Simbody {:.12f} rad ({} of our steps)\n", state.q[0],
             peer.lca.getOneQ(end, 0), stats.steps);
}

}  // namespace
}  // namespace steercal::dynamics

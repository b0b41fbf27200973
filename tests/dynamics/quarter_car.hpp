#pragma once
// Test mechanisms shared by the multibody tests and the Simbody peer comparison.

#include <cmath>

#include "steercal/dynamics/mbs/driven_joint.hpp"
#include "steercal/dynamics/mbs/embedding.hpp"
#include "steercal/dynamics/mbs/energy.hpp"
#include "steercal/dynamics/mbs/integrators.hpp"
#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::dynamics {

inline Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values) v[i++] = x;
  return v;
}

/// Kinetic plus gravitational energy at the last evaluation (force elements excluded).
inline double totalEnergy(const Embedding<double>& s) {
  return kineticEnergy(s.model(), s.bodies()) + gravitationalEnergy(s.model(), s.bodies());
}

/// Integrates with RK4 and returns the largest energy error and constraint residual.
inline std::pair<double, double> rk4Run(Embedding<double>& system, IntegrationState state,
                                        double dt, double duration) {
  IntegratorStatistics stats;
  StepWorkspace workspace;
  system.accelerations(state.q, state.qd, state.t);
  const double e0 = totalEnergy(system);
  double worst_energy = 0.0, worst_residual = 0.0;
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < steps; ++k) {
    step(system, state, dt, FixedStepMethod::RungeKutta4, stats, workspace);
    system.accelerations(state.q, state.qd, state.t);
    worst_energy = std::max(worst_energy, std::abs(totalEnergy(system) - e0));
    worst_residual = std::max({worst_residual, system.statistics().last_position_residual,
                               system.statistics().last_velocity_residual});
  }
  return {worst_energy, worst_residual};
}

inline Body revoluteBody(const char* name, double mass, Vec3 com, Mat3 inertia, int parent,
                         Vec3 origin, Vec3 axis) {
  Body b;
  b.name = name;
  b.mass = mass;
  b.com = com;
  b.inertia = inertia;
  b.joint.type = JointType::Revolute;
  b.joint.parent = parent;
  b.joint.origin = origin;
  b.joint.axis = axis;
  return b;
}

/// A spatial slider-crank: the crank turns about z, the connecting rod hangs on a spherical
/// joint at the crank pin, and its far end (body 1, point (0.3, 0, 0)) is held by `slider`
/// (a point-on-line or point-on-path constraint, whose other fields the caller sets).
inline Model sliderCrank(Constraint slider) {
  Model model;
  const int crank =
      model.addBody(revoluteBody("crank", 0.8, {0.05, 0, 0}, Vec3(2e-4, 8e-4, 8e-4).asDiagonal(),
                                 kGround, Vec3::Zero(), Vec3::UnitZ()));
  Body rod;
  rod.name = "rod";
  rod.mass = 0.5;
  rod.com = {0.15, 0, 0};
  rod.inertia = Vec3(1e-4, 4e-3, 4e-3).asDiagonal();
  rod.joint.type = JointType::Spherical;
  rod.joint.parent = crank;
  rod.joint.origin = {0.1, 0, 0};
  model.addBody(rod);
  slider.b = {1, {0.3, 0, 0}};
  model.addConstraint(slider);
  return model;
}

/// Rotation about y by f(q) = q + 0.4 sin q, and a translation 0.1·q² along x.
struct WobblyDrive {
  template <typename T>
  void operator()(const T* q, Eigen::Matrix<T, 3, 3>& r, Eigen::Matrix<T, 3, 1>& t) const {
    using std::sin;
    r = axisAngleRotation(Vec3::UnitY(), q[0] + 0.4 * sin(q[0]));
    t << 0.1 * q[0] * q[0], T(0.0), T(0.0);
  }
};

/// A pendulum carrying a second body on a driven joint that follows it by WobblyDrive.
inline Model wobblyPendulum() {
  Model model;
  model.addBody(revoluteBody("a", 1.0, {0, 0, -0.5}, Vec3(0.01, 0.02, 0.01).asDiagonal(), kGround,
                             Vec3::Zero(), Vec3::UnitY()));
  Body b = revoluteBody("b", 0.7, {0, 0, -0.3}, Vec3(0.01, 0.03, 0.01).asDiagonal(), 0,
                        {0, 0, -0.5}, Vec3::UnitY());
  b.joint.type = JointType::Driven;
  b.joint.driven = makeDrivenMotion<1>(WobblyDrive{});
  b.joint.driven_inputs = {0};
  model.addBody(b);
  return model;
}

/// The reference car's left front corner on a fixed chassis, with its coil spring: LCA and
/// UCA on revolutes, the knuckle on a spherical joint at LCA_U, closed by the upper ball
/// joint and the tie rod. 5 coordinates, 4 constraint equations, 1 degree of freedom.
struct QuarterCar {
  Model model;
  int lca = 0, uca = 0, knuckle = 0;
  BodyPoint spring_top, spring_bottom;
  double spring_rate = 0.0, spring_length = 0.0;
  explicit QuarterCar(const VehicleSpec& spec) {
    const FrontCornerSpec& c = spec.front.corner(Side::Left);
    const MassSpec& m = spec.masses;
    const Vec3 lca_b = c[FrontPoint::LCA_B], uca_b = c[FrontPoint::UCA_B],
               lca_u = c[FrontPoint::LCA_U];
    lca = model.addBody(revoluteBody("lca", m.lca[0].mass, m.lca[0].cg - lca_b, m.lca[0].inertia,
                                     kGround, lca_b, c[FrontPoint::LCA_F] - lca_b));
    uca = model.addBody(revoluteBody("uca", m.uca[0].mass, m.uca[0].cg - uca_b, m.uca[0].inertia,
                                     kGround, uca_b, c[FrontPoint::UCA_F] - uca_b));
    Body k;
    k.name = "knuckle";
    // The wheel rides on the knuckle here (no spin coordinate in this test mechanism).
    k.mass = m.knuckle[0].mass + m.front_wheel.mass;
    const Vec3 wheel = c[FrontPoint::SPINDLE];
    k.com = (m.knuckle[0].mass * m.knuckle[0].cg + m.front_wheel.mass * wheel) / k.mass - lca_u;
    k.inertia =
        m.knuckle[0].inertia + Vec3(m.front_wheel.transverse_inertia, m.front_wheel.spin_inertia,
                                    m.front_wheel.transverse_inertia)
                                   .asDiagonal()
                                   .toDenseMatrix();
    k.joint.type = JointType::Spherical;
    k.joint.parent = lca;
    k.joint.origin = lca_u - lca_b;
    knuckle = model.addBody(k);
    Constraint ball;
    ball.type = ConstraintType::Spherical;
    ball.a = {knuckle, c[FrontPoint::UCA_U] - lca_u};
    ball.b = {uca, c[FrontPoint::UCA_U] - uca_b};
    model.addConstraint(ball);
    Constraint tie_rod;
    tie_rod.type = ConstraintType::Distance;
    tie_rod.a = {knuckle, c[FrontPoint::TIEROD_U] - lca_u};
    tie_rod.b = {kGround, c[FrontPoint::TIEROD_C]};
    tie_rod.length = (c[FrontPoint::TIEROD_U] - c[FrontPoint::TIEROD_C]).norm();
    model.addConstraint(tie_rod);
    spring_top = {kGround, c[FrontPoint::SPRING_C]};
    spring_bottom = {lca, c[FrontPoint::SPRING_A] - lca_b};
    spring_rate = spec.front.spring.stiffness;
    spring_length = (c[FrontPoint::SPRING_C] - c[FrontPoint::SPRING_A]).norm() + 0.02;  // preloaded
  }
  /// The coil spring (no damper: the tests check energy).
  template <typename T>
  std::shared_ptr<const ForceElement<T>> spring() const {
    return std::make_shared<PointToPointSpringDamper<T>>(spring_top, spring_bottom, spring_rate,
                                                         0.0, spring_length);
  }
};

}  // namespace steercal::dynamics

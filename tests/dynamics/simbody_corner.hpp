#pragma once
// The reference car's double-wishbone corner (quarter_car.hpp) built in Simbody, the peer
// code of docs/validation.md, with the same bodies, joints, closing constraints, spring and
// gravity. Shared by the peer test and bench_mbs. Consumers must be compiled without NDEBUG.

#include <Simbody.h>

#include "quarter_car.hpp"
#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::dynamics {

inline SimTK::Vec3 toSimTK(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}
inline SimTK::Rotation rotationOf(const Mat3& r) {
  SimTK::Mat33 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r(i, j);
  return SimTK::Rotation(m, true);
}
inline SimTK::MassProperties massOf(const Body& body) {
  const Mat3& i = body.inertia;
  const SimTK::Inertia central(i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2));
  return {body.mass, toSimTK(body.com), central.shiftFromMassCenter(-toSimTK(body.com), body.mass)};
}

/// The same corner in Simbody: pins about the arm axes, a ball mobilizer for the knuckle on
/// the LCA, a ball constraint at UCA_U, a rod for the tie rod, the coil spring, gravity.
struct SimbodyCorner {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Pin lca, uca;
  SimTK::MobilizedBody::Ball knuckle;
  SimTK::State state;

  SimbodyCorner(const QuarterCar& car, const VehicleSpec& spec) {
    const FrontCornerSpec& c = spec.front.corner(Side::Left);
    const auto& bodies = car.model.bodies();
    SimTK::Force::UniformGravity(forces, matter, toSimTK(car.model.gravity));
    // A pin turns about the z axes of its F and M frames: put them along the arm axis, with
    // M fixed in the body so that the body frame has chassis axes at zero angle.
    auto pin = [&](const Body& body, FrontPoint front, FrontPoint back) {
      const Vec3 axis = (c[front] - c[back]).normalized();
      const SimTK::Rotation along(SimTK::UnitVec3(toSimTK(axis)), SimTK::ZAxis);
      return SimTK::MobilizedBody::Pin(matter.Ground(), SimTK::Transform(along, toSimTK(c[back])),
                                       SimTK::Body::Rigid(massOf(body)),
                                       SimTK::Transform(along, SimTK::Vec3(0)));
    };
    lca = pin(bodies[static_cast<std::size_t>(car.lca)], FrontPoint::LCA_F, FrontPoint::LCA_B);
    uca = pin(bodies[static_cast<std::size_t>(car.uca)], FrontPoint::UCA_F, FrontPoint::UCA_B);
    knuckle = SimTK::MobilizedBody::Ball(
        lca, SimTK::Transform(toSimTK(c[FrontPoint::LCA_U] - c[FrontPoint::LCA_B])),
        SimTK::Body::Rigid(massOf(bodies[static_cast<std::size_t>(car.knuckle)])),
        SimTK::Transform());
    const Vec3 lca_u = c[FrontPoint::LCA_U];
    SimTK::Constraint::Ball(knuckle, toSimTK(c[FrontPoint::UCA_U] - lca_u), uca,
                            toSimTK(c[FrontPoint::UCA_U] - c[FrontPoint::UCA_B]));
    SimTK::Constraint::Rod(knuckle, toSimTK(c[FrontPoint::TIEROD_U] - lca_u), matter.Ground(),
                           toSimTK(c[FrontPoint::TIEROD_C]),
                           (c[FrontPoint::TIEROD_U] - c[FrontPoint::TIEROD_C]).norm());
    SimTK::Force::TwoPointLinearSpring(forces, matter.Ground(), toSimTK(car.spring_top.point), lca,
                                       toSimTK(car.spring_bottom.point), car.spring_rate,
                                       car.spring_length);
    system.realizeTopology();
    state = system.getDefaultState();
  }

  /// Copies our full state (q, q̇ in our coordinates) into Simbody's.
  void setState(const Embedding<double>& ours) {
    const Eigen::VectorXd& q = ours.coordinates();
    const Eigen::VectorXd& qd = ours.speeds();
    lca.setOneQ(state, 0, q[0]);
    uca.setOneQ(state, 0, q[1]);
    lca.setOneU(state, 0, qd[0]);
    uca.setOneU(state, 0, qd[1]);
    // Our spherical joint: R = Rz(ψ)Ry(β)Rx(α) relative to the LCA, ω_rel from its rates.
    const Body& k = ours.model().bodies()[2];
    const JointMotion<double> m = jointMotion(k.joint, q.data() + 2, qd.data() + 2);
    knuckle.setQToFitRotation(state, rotationOf(m.rotation));
    system.realize(state, SimTK::Stage::Position);
    knuckle.setUToFitAngularVelocity(state, toSimTK(m.omega));
    system.realize(state, SimTK::Stage::Acceleration);
  }
};

}  // namespace steercal::dynamics

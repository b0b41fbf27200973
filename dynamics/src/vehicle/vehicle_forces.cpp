#include "steercal/dynamics/vehicle/vehicle_forces.hpp"

#include <stdexcept>

namespace steercal::dynamics {

double forwardSpeed(const VehicleModel& vehicle, const std::vector<BodyMotion<double>>& bodies) {
  const BodyMotion<double>& c = bodies[static_cast<std::size_t>(vehicle.chassis)];
  const Vec3 rho = c.rotation * vehicle.model.bodies()[static_cast<std::size_t>(vehicle.chassis)].com;
  return c.rotation.col(0).dot(c.velocity + c.omega.cross(rho));
}

namespace {

double length(const VehicleModel& vehicle, const BodyPoint& a, const BodyPoint& b) {
  return (vehicle.designPosition(a) - vehicle.designPosition(b)).norm();
}

/// A one-sided spring along a coil-over or rear spring: it pushes the ends apart by
/// k·(compression − clearance) once the element is compressed beyond `clearance` from its
/// design length.
class BumpStop final : public ForceElement<double> {
 public:
  BumpStop(BodyPoint top, BodyPoint bottom, double design_length, const BumpStopSpec& spec)
      : top_(top), bottom_(bottom), design_length_(design_length), spec_(spec) {}
  void apply(const ForceInput<double>& in, ForceOutput<double>& out) const override {
    Vec3 pa, va, pb, vb;
    pointPositionVelocity(in.bodies, top_, pa, va);
    pointPositionVelocity(in.bodies, bottom_, pb, vb);
    const Vec3 d = pb - pa;
    const double penetration = design_length_ - d.norm() - spec_.clearance;
    if (penetration <= 0.0) return;
    const Vec3 push = spec_.stiffness * penetration * d.normalized();  // on the bottom end
    addPointForce(in.model, in.bodies, bottom_, Vector3<double>(push), out.loads);
    addPointForce(in.model, in.bodies, top_, Vector3<double>(-push), out.loads);
  }
  double potentialEnergy(const ForceInput<double>& in) const override {
    Vec3 pa, va, pb, vb;
    pointPositionVelocity(in.bodies, top_, pa, va);
    pointPositionVelocity(in.bodies, bottom_, pb, vb);
    const double penetration = design_length_ - (pb - pa).norm() - spec_.clearance;
    return penetration > 0.0 ? 0.5 * spec_.stiffness * penetration * penetration : 0.0;
  }

 private:
  BodyPoint top_, bottom_;
  double design_length_;
  BumpStopSpec spec_;
};

class SpeedHoldDrive final : public ForceElement<double> {
 public:
  SpeedHoldDrive(const VehicleModel& vehicle, const SpeedHold& hold) : vehicle_(vehicle), hold_(hold) {}
  void apply(const ForceInput<double>& in, ForceOutput<double>& out) const override {
    if (in.inputs.z.size() < static_cast<std::size_t>(kSpeedHoldStateCount))
      throw std::invalid_argument("the speed hold needs its integral in the auxiliary states");
    const double force = hold_.force(forwardSpeed(vehicle_, in.bodies), in.inputs.z[kSpeedHoldIntegral]);
    for (int k = 0; k < 2; ++k) {
      const WheelIndices& w = vehicle_.wheels[static_cast<std::size_t>(k)];
      const BodyMotion<double>& b = in.bodies[static_cast<std::size_t>(w.body)];
      const Vec3 s = b.rotation * w.spin_axis_in_body;
      const Vec3 heading = s.cross(Vec3::UnitZ()).normalized();
      addPointForce(in.model, in.bodies, BodyPoint{w.body, Vec3::Zero()}, Vector3<double>(0.5 * force * heading), out.loads);
    }
  }

 private:
  const VehicleModel& vehicle_;
  SpeedHold hold_;
};

}  // namespace

VehicleForces makeVehicleForces(const VehicleSpec& spec, const VehicleModel& vehicle, const SpringPreloads& preloads,
                                const ForceOptions& options) {
  VehicleForces forces;
  const SuspensionAttachments& at = vehicle.attachments;
  for (std::size_t s = 0; s < 2; ++s) {
    forces.elements.push_back(std::make_shared<PointToPointSpringDamper<double>>(
        at.front_spring_top[s], at.front_spring_bottom[s], spec.front.spring.stiffness, spec.front.damper.damping,
        length(vehicle, at.front_spring_top[s], at.front_spring_bottom[s]), preloads.front[s]));
    forces.elements.push_back(std::make_shared<PointToPointSpringDamper<double>>(
        at.rear_spring_top[s], at.rear_spring_bottom[s], spec.rear.spring.stiffness, 0.0,
        length(vehicle, at.rear_spring_top[s], at.rear_spring_bottom[s]), preloads.rear[s]));
    forces.elements.push_back(std::make_shared<PointToPointSpringDamper<double>>(
        at.rear_damper_top[s], at.rear_damper_bottom[s], 0.0, spec.rear.damper.damping,
        length(vehicle, at.rear_damper_top[s], at.rear_damper_bottom[s])));
  }
  // Bump stops, where the vehicle file has them: on the coil-over length at the front, on
  // the spring length at the rear.
  for (std::size_t k = 0; k < 2; ++k) {
    if (spec.front.bump_stop)
      forces.elements.push_back(std::make_shared<BumpStop>(at.front_spring_top[k], at.front_spring_bottom[k],
                                                           length(vehicle, at.front_spring_top[k], at.front_spring_bottom[k]),
                                                           *spec.front.bump_stop));
    if (spec.rear.bump_stop)
      forces.elements.push_back(std::make_shared<BumpStop>(at.rear_spring_top[k], at.rear_spring_bottom[k],
                                                           length(vehicle, at.rear_spring_top[k], at.rear_spring_bottom[k]),
                                                           *spec.rear.bump_stop));
  }
  // The bar twists with the difference of the two sides' bump travel; bump is a positive
  // left and a negative right LCA angle, so Δ = θ_L + θ_R.
  forces.elements.push_back(std::make_shared<CoordinateSpringDamper<double>>(
      vehicle.lca_coordinate[0], vehicle.lca_coordinate[1], spec.front.anti_roll_bar.stiffness, 0.0, 0.0, -1.0));
  for (WheelPosition p : kWheelPositions) {
    const WheelIndices& w = vehicle.wheels[static_cast<std::size_t>(p)];
    auto tyre = std::make_shared<Tyre<double>>(w.front ? spec.tyres.front : spec.tyres.rear, w.body, w.spin_coordinate,
                                               w.spin_axis_in_body, options.longitudinal);
    forces.tyres[static_cast<std::size_t>(p)] = tyre;
    forces.elements.push_back(tyre);
  }
  if (options.speed_hold) forces.elements.push_back(std::make_shared<SpeedHoldDrive>(vehicle, *options.speed_hold));
  return forces;
}

}  // namespace steercal::dynamics

#include "suspension_forces.hpp"

namespace steercal::dynamics {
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

}  // namespace

void addSuspensionForces(const VehicleSpec& spec, const VehicleModel& vehicle,
                         const SpringPreloads& preloads, ForceElements<double>& elements) {
  const SuspensionAttachments& at = vehicle.attachments;
  for (std::size_t s = 0; s < 2; ++s) {
    elements.push_back(std::make_shared<PointToPointSpringDamper<double>>(
        at.front_spring_top[s], at.front_spring_bottom[s], spec.front.spring.stiffness,
        spec.front.damper.damping,
        length(vehicle, at.front_spring_top[s], at.front_spring_bottom[s]), preloads.front[s]));
    elements.push_back(std::make_shared<PointToPointSpringDamper<double>>(
        at.rear_spring_top[s], at.rear_spring_bottom[s], spec.rear.spring.stiffness, 0.0,
        length(vehicle, at.rear_spring_top[s], at.rear_spring_bottom[s]), preloads.rear[s]));
    elements.push_back(std::make_shared<PointToPointSpringDamper<double>>(
        at.rear_damper_top[s], at.rear_damper_bottom[s], 0.0, spec.rear.damper.damping,
        length(vehicle, at.rear_damper_top[s], at.rear_damper_bottom[s])));
  }
  // Bump stops, where the vehicle file has them: on the coil-over length at the front, on
  // the spring length at the rear.
  for (std::size_t k = 0; k < 2; ++k) {
    if (spec.front.bump_stop)
      elements.push_back(std::make_shared<BumpStop>(
          at.front_spring_top[k], at.front_spring_bottom[k],
          length(vehicle, at.front_spring_top[k], at.front_spring_bottom[k]),
          *spec.front.bump_stop));
    if (spec.rear.bump_stop)
      elements.push_back(std::make_shared<BumpStop>(
          at.rear_spring_top[k], at.rear_spring_bottom[k],
          length(vehicle, at.rear_spring_top[k], at.rear_spring_bottom[k]), *spec.rear.bump_stop));
  }
  // The bar twists with the difference of the two sides' bump travel; bump is a positive
  // left and a negative right LCA angle, so Δ = θ_L + θ_R.
  elements.push_back(std::make_shared<CoordinateSpringDamper<double>>(
      vehicle.coordinate(VehicleCoordinate::LcaLeft),
      vehicle.coordinate(VehicleCoordinate::LcaRight), spec.front.anti_roll_bar.stiffness, 0.0, 0.0,
      -1.0));
}

}  // namespace steercal::dynamics

#include "suspension_forces.hpp"

#include "steercal/dynamics/vehicle/stop_law.hpp"

namespace steercal::dynamics {
namespace {

double length(const VehicleModel& vehicle, const BodyPoint& a, const BodyPoint& b) {
  return (vehicle.designPosition(a) - vehicle.designPosition(b)).norm();
}

/// A wheel's bump and rebound stops (docs/forces.md): on its travel s, the height of
/// `point` above its design height along the chassis's z axis. Beyond a gap the stop pushes
/// the point and the chassis apart (bump) or together (rebound), along the chassis's z axis
/// and through the point, so that its power is exactly force · ṡ and its energy ∫ force ds.
class TravelStops final : public ForceElement<double> {
 public:
  TravelStops(int chassis, BodyPoint point, double design_height, const SuspensionStopsSpec& spec)
      : chassis_(chassis), point_(point), design_height_(design_height), laws_(spec) {}
  void apply(const ForceInput<double>& in, ForceOutput<double>& out) const override {
    const Travel t = travel(in);
    const double up = laws_.upwardForce(t.s, t.rate);
    if (up == 0.0) return;
    const BodyMotion<double>& c = in.bodies[static_cast<std::size_t>(chassis_)];
    const Vec3 force = up * t.axis;
    addPointForce(in.model, in.bodies, point_, force, out.loads);
    const BodyPoint on_chassis{chassis_, c.rotation.transpose() * (t.position - c.origin)};
    addPointForce(in.model, in.bodies, on_chassis, Vec3(-force), out.loads);
  }
  double potentialEnergy(const ForceInput<double>& in) const override {
    return laws_.energy(travel(in).s);
  }

 private:
  struct Travel {
    Vec3 position, axis;
    double s, rate;
  };
  Travel travel(const ForceInput<double>& in) const {
    const BodyMotion<double>& c = in.bodies[static_cast<std::size_t>(chassis_)];
    Vec3 p, v;
    pointPositionVelocity(in.bodies, point_, p, v);
    const Vec3 axis = c.rotation.col(2);
    const Vec3 chassis_velocity = c.velocity + c.omega.cross(p - c.origin);
    return {p, axis, axis.dot(p - c.origin) - design_height_, axis.dot(v - chassis_velocity)};
  }

  int chassis_;
  BodyPoint point_;
  double design_height_;
  WheelStopLaws laws_;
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
  // The stops, where the vehicle file has them, at each wheel's travel point.
  for (WheelPosition w : kWheelPositions) {
    const bool front = w == WheelPosition::FrontLeft || w == WheelPosition::FrontRight;
    const SuspensionStopsSpec& stops = front ? spec.front.stops : spec.rear.stops;
    if (!stops.bump && !stops.rebound) continue;
    const BodyPoint& point = at.travel_point[static_cast<std::size_t>(w)];
    const double design_height = vehicle.designPosition(point).z() -
                                 vehicle.designPosition({vehicle.chassis, Vec3::Zero()}).z();
    elements.push_back(std::make_shared<TravelStops>(vehicle.chassis, point, design_height, stops));
  }
  // The bar twists with the difference of the two sides' bump travel; bump is a positive
  // left and a negative right LCA angle, so Δ = θ_L + θ_R.
  elements.push_back(std::make_shared<CoordinateSpringDamper<double>>(
      vehicle.coordinate(VehicleCoordinate::LcaLeft),
      vehicle.coordinate(VehicleCoordinate::LcaRight), spec.front.anti_roll_bar.stiffness, 0.0, 0.0,
      -1.0));
}

}  // namespace steercal::dynamics

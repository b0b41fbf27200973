#include "vehicle_build.hpp"

namespace steercal::dynamics {

RigidBodySpec pointMass(double mass, const Vec3& at) {
  return {mass, at, Mat3::Zero()};
}

Body makeBody(std::string name, const RigidBodySpec& mass, const Vec3& frame_origin, JointType type,
              int parent, const Vec3& joint_origin, const Vec3& axis) {
  Body b;
  b.name = std::move(name);
  b.mass = mass.mass;
  b.com = mass.mass > 0.0 ? Vec3(mass.cg - frame_origin) : Vec3::Zero();
  b.inertia = mass.inertia;  // chassis axes = body axes at design
  b.joint.type = type;
  b.joint.parent = parent;
  b.joint.origin = joint_origin;
  b.joint.axis = axis;
  return b;
}

RigidBodySpec wheelCarrierShare(const WheelInertiaSpec& wheel, const Vec3& centre,
                                const Vec3& spin_axis) {
  return {wheel.mass, centre, wheelInertia({0.0, 0.0, wheel.transverse_inertia}, spin_axis)};
}

WheelInertiaSpec wheelOwnInertia(const WheelInertiaSpec& wheel, bool decoupled_spins) {
  return decoupled_spins ? WheelInertiaSpec{0.0, wheel.spin_inertia, 0.0} : wheel;
}

void addWheel(VehicleBuild& build, WheelPosition position, const WheelInertiaSpec& own,
              const Vec3& centre, int parent, const Vec3& joint_origin, const Vec3& axis,
              std::shared_ptr<const DrivenMotion> driven, std::vector<int> driven_inputs) {
  const bool front = position == WheelPosition::FrontLeft || position == WheelPosition::FrontRight;
  const Side side = position == WheelPosition::FrontLeft || position == WheelPosition::RearLeft
                        ? Side::Left
                        : Side::Right;
  Body w = makeBody(std::string("wheel_") + wheelPositionName(position), {}, centre,
                    JointType::Revolute, parent, joint_origin, axis);
  w.mass = own.mass;
  w.inertia = wheelInertia(own, axis);
  w.joint.driven = std::move(driven);
  w.joint.driven_inputs = std::move(driven_inputs);
  WheelIndices& wheel = build.vehicle.wheels[static_cast<std::size_t>(position)];
  wheel.body = build.addBody(w);
  build.name(wheel.body, std::array{wheelSpin(position)});
  wheel.spin_coordinate = build.firstCoordinate(wheel.body);
  wheel.spin_axis_in_body = axis;
  wheel.front = front;
  wheel.side = side;
}

}  // namespace steercal::dynamics

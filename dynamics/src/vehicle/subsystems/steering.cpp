#include "steering.hpp"

namespace steercal::dynamics {

namespace {

/// A part of the column turning about the column's axis, which the models take as the
/// chassis's longitudinal axis; only its polar inertia counts.
int addColumnPart(VehicleBuild& build, const char* name, double polar_inertia,
                  VehicleCoordinate coordinate) {
  const Vec3 axis = Vec3::UnitX();
  Body part = makeBody(name, {0.0, Vec3::Zero(), Mat3::Zero()}, Vec3::Zero(), JointType::Revolute,
                       build.vehicle.chassis, Vec3::Zero(), axis);
  part.inertia = polar_inertia * axis * axis.transpose();
  const int body = build.addBody(part);
  build.name(body, std::array{coordinate});
  return body;
}

}  // namespace

void addSteering(VehicleBuild& build) {
  const SteeringSpec& steering = build.spec.steering;
  VehicleModel& v = build.vehicle;
  v.rack_pinion_gain = steering.rack_pinion_gain;
  v.pinion_polar_inertia = steering.pinion_polar_inertia;
  if (v.steering_mode == SteeringMode::Torque) {
    // The steering wheel above the torsion bar, and the rest of the column's inertia on the
    // pinion below it.
    v.column = steering.column;
    const double wheel = steering.column->steering_wheel_inertia;
    addColumnPart(build, "steering_wheel", wheel, VehicleCoordinate::SteeringWheel);
    build.pinion = addColumnPart(build, "pinion", steering.pinion_polar_inertia - wheel,
                                 VehicleCoordinate::Pinion);
  } else if (build.recipe.pinion) {
    build.pinion =
        addColumnPart(build, "pinion", steering.pinion_polar_inertia, VehicleCoordinate::Pinion);
  }
  v.rack = build.addBody(makeBody("rack", pointMass(steering.rack_mass, Vec3::Zero()), Vec3::Zero(),
                                  JointType::Prismatic, v.chassis, Vec3::Zero(), Vec3::UnitY()));
  build.name(v.rack, std::array{VehicleCoordinate::Rack});
}

void addRackPinionGear(VehicleBuild& build) {
  if (build.pinion < 0) return;
  Constraint gear;  // r = c·θ_pinion
  gear.type = ConstraintType::Gear;
  gear.coordinate = build.vehicle.coordinate(VehicleCoordinate::Rack);
  gear.other = build.vehicle.coordinate(VehicleCoordinate::Pinion);
  gear.ratio = build.spec.steering.rack_pinion_gain;
  build.vehicle.model.addConstraint(gear);
}

void addRackDriver(VehicleBuild& build, RackMotion rack) {
  Constraint driver;
  driver.type = ConstraintType::Driving;
  driver.coordinate = build.vehicle.coordinate(VehicleCoordinate::Rack);
  driver.motion = std::move(rack);
  build.vehicle.model.addConstraint(driver);
}

}  // namespace steercal::dynamics

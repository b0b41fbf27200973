#include "steering.hpp"

namespace steercal::dynamics {

void addSteering(VehicleBuild& build) {
  const SteeringSpec& steering = build.spec.steering;
  VehicleModel& v = build.vehicle;
  v.rack_pinion_gain = steering.rack_pinion_gain;
  v.pinion_polar_inertia = steering.pinion_polar_inertia;
  if (build.recipe.pinion) {
    // The pinion and column turn about a longitudinal axis; only their polar inertia counts.
    const Vec3 axis = Vec3::UnitX();
    Body p = makeBody("pinion", {0.0, Vec3::Zero(), Mat3::Zero()}, Vec3::Zero(),
                      JointType::Revolute, v.chassis, Vec3::Zero(), axis);
    p.inertia = steering.pinion_polar_inertia * axis * axis.transpose();
    build.pinion = build.addBody(p);
    build.name(build.pinion, std::array{VehicleCoordinate::Pinion});
  }
  v.rack = build.addBody(makeBody("rack", pointMass(steering.rack_mass, Vec3::Zero()), Vec3::Zero(),
                                  JointType::Prismatic, v.chassis, Vec3::Zero(), Vec3::UnitY()));
  build.name(v.rack, std::array{VehicleCoordinate::Rack});
}

void addRackPinionGear(VehicleBuild& build) {
  if (!build.recipe.pinion) return;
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

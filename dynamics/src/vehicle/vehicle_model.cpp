#include "steercal/dynamics/vehicle/vehicle_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "subsystems/chassis.hpp"
#include "subsystems/front_corner.hpp"
#include "subsystems/rear_axle.hpp"
#include "subsystems/steering.hpp"
#include "subsystems/vehicle_build.hpp"

namespace steercal::dynamics {

const char* wheelPositionName(WheelPosition position) {
  switch (position) {
    case WheelPosition::FrontLeft:
      return "fl";
    case WheelPosition::FrontRight:
      return "fr";
    case WheelPosition::RearLeft:
      return "rl";
    case WheelPosition::RearRight:
      return "rr";
  }
  return "?";
}

double VehicleModel::wheelHeight(Side side, double lca_angle) const {
  const std::size_t s = sideIndex(side);
  return lca_height_amplitude[s] * std::cos(lca_angle - lca_height_phase[s]) - lca_height_offset[s];
}

Vec3 VehicleModel::designPosition(const BodyPoint& point) const {
  Vec3 position = point.point;
  for (int body = point.body; body != kGround;
       body = model.bodies()[static_cast<std::size_t>(body)].joint.parent)
    position += model.bodies()[static_cast<std::size_t>(body)].joint.origin;
  return position;
}

RigidBodySpec combineBodies(const std::vector<RigidBodySpec>& parts) {
  RigidBodySpec total;
  for (const RigidBodySpec& p : parts) {
    total.mass += p.mass;
    total.cg += p.mass * p.cg;
  }
  if (total.mass > 0.0) total.cg /= total.mass;
  for (const RigidBodySpec& p : parts) {
    const Vec3 d = p.cg - total.cg;
    total.inertia += p.inertia + p.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  return total;
}

RigidBodySpec wholeVehicle(const VehicleModel& vehicle) {
  std::vector<RigidBodySpec> parts;
  for (std::size_t k = 0; k < vehicle.model.bodies().size(); ++k) {
    const Body& b = vehicle.model.bodies()[k];
    parts.push_back({b.mass, vehicle.designPosition({static_cast<int>(k), b.com}), b.inertia});
  }
  return combineBodies(parts);
}

Mat3 wheelInertia(const WheelInertiaSpec& wheel, const Vec3& spin_axis) {
  const Mat3 axial = spin_axis * spin_axis.transpose();
  return wheel.spin_inertia * axial + wheel.transverse_inertia * (Mat3::Identity() - axial);
}

namespace {

/// The independent coordinates, in the order the state vector holds them: the chassis's
/// six, the two LCA angles, the axle's bounce and roll, the four spins.
constexpr VehicleCoordinate kIndependent[] = {
    VehicleCoordinate::ChassisX,      VehicleCoordinate::ChassisY,
    VehicleCoordinate::ChassisZ,      VehicleCoordinate::ChassisRoll,
    VehicleCoordinate::ChassisPitch,  VehicleCoordinate::ChassisYaw,
    VehicleCoordinate::LcaLeft,       VehicleCoordinate::LcaRight,
    VehicleCoordinate::RearAxleZ,     VehicleCoordinate::RearAxleRoll,
    VehicleCoordinate::SpinFrontLeft, VehicleCoordinate::SpinFrontRight,
    VehicleCoordinate::SpinRearLeft,  VehicleCoordinate::SpinRearRight};

void chooseIndependent(VehicleModel& v, bool decoupled_spins) {
  for (VehicleCoordinate name : kIndependent) v.independent.push_back(v.coordinate(name));
  if (v.steering_mode == SteeringMode::Torque)
    for (VehicleCoordinate name : {VehicleCoordinate::Rack, VehicleCoordinate::SteeringWheel})
      v.independent.push_back(v.coordinate(name));
  if (decoupled_spins)
    for (WheelPosition p : kWheelPositions) v.decoupled.push_back(v.coordinate(wheelSpin(p)));
}

/// A model's Table 1 counts in its steering mode. Table 1's freedoms include the rack's,
/// which angle mode then drives; torque mode adds the steering wheel's, and a pinion with
/// its gear to a model without one.
TableOneCounts expectedCounts(const VehicleModelEntry& entry, SteeringMode mode) {
  TableOneCounts counts = entry.counts;
  if (mode == SteeringMode::Angle) return counts;
  const int pinion = entry.recipe.pinion ? 0 : 1;
  counts.bodies += 1 + pinion;
  counts.coordinates += 1 + pinion;
  counts.loop_equations += pinion;
  counts.degrees_of_freedom += 1;
  return counts;
}

/// The built model against its Table 1 row in the registry.
void checkCounts(const VehicleModel& v, const VehicleModelEntry& entry) {
  const TableOneCounts want = expectedCounts(entry, v.steering_mode);
  const int bodies = static_cast<int>(v.model.bodies().size()),
            coordinates = v.model.coordinateCount();
  if (bodies != want.bodies || coordinates != want.coordinates ||
      v.loop_equations != want.loop_equations ||
      coordinates - v.loop_equations != want.degrees_of_freedom)
    throw std::logic_error(std::string("Model ") + entry.name + " was built with " +
                           std::to_string(bodies) + " bodies, " + std::to_string(coordinates) +
                           " coordinates and " + std::to_string(v.loop_equations) +
                           " loop equations, not its Table 1 counts");
}

}  // namespace

Eigen::Index VehicleModel::independentIndex(VehicleCoordinate name) const {
  const int wanted = coordinate(name);
  for (std::size_t k = 0; k < independent.size(); ++k)
    if (independent[k] == wanted) return static_cast<Eigen::Index>(k);
  throw std::logic_error("coordinate is not independent");
}

namespace {

/// The model in either steering mode: `rack` drives the rack in angle mode, `torque` the
/// steering wheel in torque mode.
VehicleModel buildModel(const VehicleSpec& spec, VehicleModelKind kind, RackMotion rack,
                        WheelTorque torque, const SteeringFunctionPair& steering) {
  const VehicleModelEntry& entry = vehicleModel(kind);
  if (entry.needs_coefficients && (!steering[0] || !steering[1]))
    throw std::invalid_argument(std::string("Model ") + entry.name +
                                " needs the steering and camber functions of both front wheels");
  if (entry.needs_wheel_path)
    for (const auto& functions : steering)
      if (!functions->wheel_centre || functions->frame != fit::Frame::Chassis)
        throw std::invalid_argument(std::string("Model ") + entry.name +
                                    " needs chassis-frame functions of both front wheels with "
                                    "their wheel centres' paths");
  VehicleModel v;
  v.kind = kind;
  v.steering = steering;
  if (torque) {
    v.steering_mode = SteeringMode::Torque;
    v.wheel_torque = std::move(torque);
  }
  VehicleBuild build{spec, entry.recipe, steering, v};
  const FrontCornerVariant& front = *entry.recipe.front_corner;
  // Bodies first, then the loop closures, each in the same subsystem order.
  addChassis(build, front);
  addSteering(build);
  for (Side side : kBothSides) front.bodies(build, side);
  addRearAxle(build);
  for (Side side : kBothSides) front.loop_closures(build, side);
  addRearLinks(build);
  addRackPinionGear(build);
  v.loop_equations = v.model.constraintEquationCount();
  if (v.steering_mode == SteeringMode::Angle) addRackDriver(build, std::move(rack));
  chooseIndependent(v, entry.recipe.decoupled_spins);
  checkCounts(v, entry);
  return v;
}

}  // namespace

VehicleModel buildVehicleModel(const VehicleSpec& spec, VehicleModelKind kind, RackMotion rack,
                               const SteeringFunctionPair& steering) {
  return buildModel(spec, kind, std::move(rack), {}, steering);
}

VehicleModel buildTorqueSteeredVehicleModel(const VehicleSpec& spec, VehicleModelKind kind,
                                            WheelTorque torque,
                                            const SteeringFunctionPair& steering) {
  const char* missing = !spec.steering.column          ? "steering.column"
                        : !spec.steering.rack_end_stop ? "steering.rack_end_stop"
                                                       : nullptr;
  if (missing)
    throw std::invalid_argument(std::string("torque mode steers the car by the driver's torque "
                                            "on a steering wheel, a torsion bar and a free rack: "
                                            "the vehicle file '") +
                                spec.name + "' needs " + missing + " (docs/vehicle-file.md)");
  return buildModel(spec, kind, {}, std::move(torque), steering);
}

}  // namespace steercal::dynamics

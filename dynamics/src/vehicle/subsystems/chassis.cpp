#include "chassis.hpp"

namespace steercal::dynamics {

void addChassis(VehicleBuild& build, const FrontCornerVariant& front) {
  std::vector<RigidBodySpec> parts{build.spec.masses.chassis};
  for (Side side : kBothSides) front.chassis_parts(build.spec, side, parts);
  VehicleModel& v = build.vehicle;
  v.chassis = build.addBody(makeBody("chassis", combineBodies(parts), Vec3::Zero(), JointType::Free,
                                     kGround, Vec3::Zero()));
  using C = VehicleCoordinate;
  build.name(v.chassis, std::array{C::ChassisX, C::ChassisY, C::ChassisZ, C::ChassisRoll,
                                   C::ChassisPitch, C::ChassisYaw});
}

}  // namespace steercal::dynamics

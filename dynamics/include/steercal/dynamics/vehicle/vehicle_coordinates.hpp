#pragma once
// Named coordinate handles of a vehicle model. The subsystem builders register where each
// named coordinate landed in q; everything else asks by name, never by number, so a model
// may order its bodies as it likes.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>

#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::dynamics {

enum class VehicleCoordinate {
  ChassisX,
  ChassisY,
  ChassisZ,
  ChassisRoll,
  ChassisPitch,
  ChassisYaw,  // free joint to ground
  Pinion,
  Rack,
  SteeringWheel,  // torque mode: the steering wheel above the torsion bar
  LcaLeft,
  LcaRight,  // LCA angles, right-hand rule about LCA_B → LCA_F
  UcaLeft,
  UcaRight,  // Model 1's UCA angles
  RearAxleX,
  RearAxleY,
  RearAxleZ,
  RearAxleRoll,
  RearAxlePitch,
  RearAxleYaw,  // axle on chassis
  SpinFrontLeft,
  SpinFrontRight,
  SpinRearLeft,
  SpinRearRight,  // by WheelPosition
  Count
};

/// The LCA angle of one side.
constexpr VehicleCoordinate lcaAngle(Side side) {
  return side == Side::Left ? VehicleCoordinate::LcaLeft : VehicleCoordinate::LcaRight;
}

/// Where each named coordinate is in q; -1 until a builder registers it.
class CoordinateHandles {
 public:
  CoordinateHandles() { index_.fill(-1); }
  /// A builder's registration; a name registers once.
  void add(VehicleCoordinate name, int coordinate) {
    int& slot = index_[static_cast<std::size_t>(name)];
    if (slot != -1) throw std::logic_error("coordinate handle registered twice");
    slot = coordinate;
  }
  bool has(VehicleCoordinate name) const { return index_[static_cast<std::size_t>(name)] != -1; }
  /// The index in q; throws std::logic_error for a name this model does not have.
  int operator[](VehicleCoordinate name) const {
    const int coordinate = index_[static_cast<std::size_t>(name)];
    if (coordinate == -1)
      throw std::logic_error("this vehicle model has no coordinate #" +
                             std::to_string(static_cast<int>(name)));
    return coordinate;
  }

 private:
  std::array<int, static_cast<std::size_t>(VehicleCoordinate::Count)> index_{};
};

}  // namespace steercal::dynamics

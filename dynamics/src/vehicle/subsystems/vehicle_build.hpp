#pragma once
// One vehicle model under construction, shared by the subsystem builders: the inputs, the
// model so far, and the body indices one builder leaves for a later one (the knuckles for
// the loop closures, the pinion for the gear).

#include <array>
#include <memory>
#include <string>

#include "steercal/dynamics/vehicle/vehicle_model.hpp"

namespace steercal::dynamics {

using SteeringFunctionPair = std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>;

struct VehicleBuild {
  const VehicleSpec& spec;
  const ModelRecipe& recipe;
  const SteeringFunctionPair& steering;  // by side, for a model with coefficient files
  VehicleModel& vehicle;
  int pinion = -1;
  std::array<int, 2> knuckle{-1, -1}, uca{-1, -1};  // by side
  Vec3 axle_centre = Vec3::Zero();                  // the rear axle's frame origin

  /// Adds a body to the model and returns its index.
  int addBody(const Body& body) { return vehicle.model.addBody(body); }
  /// The first coordinate of a body's joint in q.
  int firstCoordinate(int body) const {
    return vehicle.model.bodies()[static_cast<std::size_t>(body)].first_coordinate;
  }
  /// Registers the names of a body's joint coordinates, in joint order.
  template <std::size_t N>
  void name(int body, const std::array<VehicleCoordinate, N>& names) {
    for (std::size_t k = 0; k < N; ++k)
      vehicle.coordinates.add(names[k], firstCoordinate(body) + static_cast<int>(k));
  }
};

RigidBodySpec pointMass(double mass, const Vec3& at);

/// A body whose frame is at `frame_origin` (chassis frame, chassis axes at design), with
/// `mass` about its CG, on a joint at `joint_origin` in its parent's frame.
Body makeBody(std::string name, const RigidBodySpec& mass, const Vec3& frame_origin, JointType type,
              int parent, const Vec3& joint_origin, const Vec3& axis = Vec3::UnitZ());

/// With decoupled spins, the wheel's mass and transverse inertia ride on its carrier (this
/// part, for the carrier's parts) and the wheel body keeps only its spin inertia.
RigidBodySpec wheelCarrierShare(const WheelInertiaSpec& wheel, const Vec3& centre,
                                const Vec3& spin_axis);
WheelInertiaSpec wheelOwnInertia(const WheelInertiaSpec& wheel, bool decoupled_spins);

/// A wheel spinning about `axis` at `centre` on `parent`, in a joint frame that `driven`
/// turns when given; registers it at `position` with its spin coordinate.
void addWheel(VehicleBuild& build, WheelPosition position, const WheelInertiaSpec& own,
              const Vec3& centre, int parent, const Vec3& joint_origin, const Vec3& axis,
              std::shared_ptr<const DrivenMotion> driven = nullptr,
              std::vector<int> driven_inputs = {});

}  // namespace steercal::dynamics

#pragma once
#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::dynamics {

/// The UCA's share carried by the ball joint (Models 2–4, docs/vehicle-models.md): its CG's
/// distance from the UCA axis over the ball joint's. The rest stays on the chassis at the point
/// that keeps the first moment, with the arm's own inertia.
struct UcaSplit {
  RigidBodySpec knuckle_part, chassis_part;
};
UcaSplit splitUca(const VehicleSpec& spec, Side side);

}  // namespace steercal::dynamics

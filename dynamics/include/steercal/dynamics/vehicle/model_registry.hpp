#pragma once
// The registry of vehicle models: for each model its CLI name, what it is, whether it
// needs coefficient files, its recipe of subsystems and the counts of paper Table 1 it must
// have. The builder, the CLI's --model choices, compare and bench read it; adding a model
// is an entry here (and a builder if it needs a new subsystem variant).

#include <string>
#include <vector>

namespace steercal::dynamics {

enum class VehicleModelKind { Model1, Model2, Model3, Model4, Model4k };

/// A front-corner builder (dynamics/src/vehicle/subsystems/front_corner.hpp).
struct FrontCornerVariant;

/// Which subsystem builders make the model, in the builder's fixed order: chassis,
/// steering, the two front corners, the rear axle and its links.
struct ModelRecipe {
  const FrontCornerVariant* front_corner = nullptr;
  bool pinion = true;            // steering: a pinion geared to the rack, or the rack alone
  bool decoupled_spins = false;  // wheel mass and transverse inertia on the carriers, spins 1×1
};

/// Paper Table 1: degrees of freedom = coordinates − loop equations (the rack's driving
/// constraint comes on top).
struct TableOneCounts {
  int bodies = 0, coordinates = 0, loop_equations = 0, degrees_of_freedom = 0;
};

struct VehicleModelEntry {
  VehicleModelKind kind;
  const char* name;  // as the CLI spells it
  const char* description;
  bool needs_coefficients;  // the steering and camber functions of both front wheels
  bool needs_wheel_path;    // and their wheel centres' paths (Model 4k)
  ModelRecipe recipe;
  TableOneCounts counts;
};

/// Every model, in CLI order.
const std::vector<VehicleModelEntry>& vehicleModels();
const VehicleModelEntry& vehicleModel(VehicleModelKind kind);
/// nullptr for a name that is no model's.
const VehicleModelEntry* findVehicleModel(const std::string& name);
std::vector<std::string> vehicleModelNames();
const char* vehicleModelName(VehicleModelKind kind);

}  // namespace steercal::dynamics

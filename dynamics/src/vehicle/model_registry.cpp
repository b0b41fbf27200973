#include "steercal/dynamics/vehicle/model_registry.hpp"

#include <stdexcept>

#include "subsystems/front_corner.hpp"

namespace steercal::dynamics {

const std::vector<VehicleModelEntry>& vehicleModels() {
  static const std::vector<VehicleModelEntry> models = {
      {VehicleModelKind::Model1,
       "1",
       "the full multibody model: UCA and LCA bodies, ball joints, tie rods, rack and pinion",
       false,
       false,
       {&kDoubleWishbone, true, false},
       {14, 28, 13, 15}},
      {VehicleModelKind::Model2,
       "2",
       "Model 1 with the UCA as a revolute-spherical composite, its mass split",
       false,
       false,
       {&kRevoluteSphericalComposite, true, false},
       {12, 26, 11, 15}},
      {VehicleModelKind::Model3,
       "3",
       "Model 2 with the wheel spins decoupled (wheel mass on the carriers)",
       false,
       false,
       {&kRevoluteSphericalComposite, true, true},
       {12, 26, 11, 15}},
      {VehicleModelKind::Model4,
       "4",
       "the real-time model: front wheels on the LCAs, steered by fitted functions (needs "
       "--coeffs)",
       true,
       false,
       {&kSwingArm, false, true},
       {9, 19, 4, 15}},
      {VehicleModelKind::Model4k,
       "4k",
       "Model 4 with the wheel carriers on the kinematics' path: the wheel centre and spin axis "
       "follow fitted functions of (z, r) (needs --coeffs)",
       true,
       true,
       {&kKinematicSwingArm, false, true},
       {11, 19, 4, 15}},
  };
  return models;
}

const VehicleModelEntry& vehicleModel(VehicleModelKind kind) {
  for (const VehicleModelEntry& entry : vehicleModels())
    if (entry.kind == kind) return entry;
  throw std::logic_error("a vehicle model kind without a registry entry");
}

const VehicleModelEntry* findVehicleModel(const std::string& name) {
  for (const VehicleModelEntry& entry : vehicleModels())
    if (name == entry.name) return &entry;
  return nullptr;
}

std::vector<std::string> vehicleModelNames() {
  std::vector<std::string> names;
  for (const VehicleModelEntry& entry : vehicleModels()) names.emplace_back(entry.name);
  return names;
}

const char* vehicleModelName(VehicleModelKind kind) {
  return vehicleModel(kind).name;
}

}  // namespace steercal::dynamics

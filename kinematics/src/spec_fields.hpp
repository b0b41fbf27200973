#pragma once
// The plain-number sections of a vehicle file, listed once: the reader reads them and the
// validator checks them from the same tables, so a key and its unit cannot drift apart.

#include <array>
#include <string_view>

#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::fields {

/// A plain number of a spec struct, its file key and unit.
template <typename Spec>
struct NumberField {
  std::string_view key;
  std::string_view unit;
  double Spec::*member;
};

inline constexpr std::array<NumberField<SteeringSpec>, 4> kSteering{
    {{"rack_travel", "m", &SteeringSpec::rack_travel},
     {"rack_pinion_gain", "m/rad", &SteeringSpec::rack_pinion_gain},
     {"rack_mass", "kg", &SteeringSpec::rack_mass},
     {"pinion_polar_inertia", "kg·m²", &SteeringSpec::pinion_polar_inertia}}};

inline constexpr std::array<NumberField<TyreSpec>, 10> kTyre{
    {{"unloaded_radius", "m", &TyreSpec::unloaded_radius},
     {"vertical_stiffness", "N/m", &TyreSpec::vertical_stiffness},
     {"vertical_damping", "N·s/m", &TyreSpec::vertical_damping},
     {"nominal_load", "N", &TyreSpec::nominal_load},
     {"cornering_stiffness", "N/rad", &TyreSpec::cornering_stiffness},
     {"friction_coefficient", "", &TyreSpec::friction_coefficient},
     {"camber_stiffness", "N/rad", &TyreSpec::camber_stiffness},
     {"pneumatic_trail", "m", &TyreSpec::pneumatic_trail},
     {"rolling_resistance", "", &TyreSpec::rolling_resistance},
     {"longitudinal_stiffness", "N", &TyreSpec::longitudinal_stiffness}}};

}  // namespace steercal::fields

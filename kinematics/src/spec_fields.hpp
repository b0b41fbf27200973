#pragma once
// The plain-number sections of a vehicle file, listed once: the reader reads them and the
// validator checks them from the same tables, so a key and its unit cannot drift apart.

#include <array>
#include <string_view>

#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::fields {

/// The values a real road vehicle can have, from a kart to a heavy truck, with a margin
/// (docs/vehicle-file.md, "Plausible ranges"). A value outside is a typo or a unit mistake;
/// accepted, it would make the equations of motion stiff or singular rather than give a
/// result. `low` is exclusive when it is zero (the value must be positive), unless zero is
/// allowed (a friction or a gain that may be absent).
struct PlausibleRange {
  double low;
  double high;
  std::string_view reason;
  bool zero_allowed = false;
};

/// A plain number of a spec struct, its file key, unit and plausible range.
template <typename Spec>
struct NumberField {
  std::string_view key;
  std::string_view unit;
  double Spec::*member;
  PlausibleRange range;
};

inline constexpr std::array<NumberField<SteeringSpec>, 4> kSteering{{
    {"rack_travel",
     "m",
     &SteeringSpec::rack_travel,
     {1e-3, 0.5, "a steering rack moves millimetres to decimetres each way"}},
    {"rack_pinion_gain",
     "m/rad",
     &SteeringSpec::rack_pinion_gain,
     {1e-3, 0.1, "rack-and-pinion gears move the rack 6-12 mm per radian of pinion"}},
    {"rack_mass",
     "kg",
     &SteeringSpec::rack_mass,
     {0.01, 200.0, "a rack weighs a few kilograms, a truck's tens"}},
    {"pinion_polar_inertia",
     "kg·m²",
     &SteeringSpec::pinion_polar_inertia,
     {1e-6, 10.0, "a steering column and wheel have 0.01-0.1 kg·m²"}},
}};

inline constexpr std::array<NumberField<SteeringColumnSpec>, 5> kSteeringColumn{{
    {"steering_wheel_inertia",
     "kg·m²",
     &SteeringColumnSpec::steering_wheel_inertia,
     {1e-4, 1.0, "a steering wheel has 0.02-0.06 kg·m², a truck's up to 0.3"}},
    {"torsion_bar_stiffness",
     "N·m/rad",
     &SteeringColumnSpec::torsion_bar_stiffness,
     {10.0, 1e5, "power-steering torsion bars have 100-300 N·m/rad, a column without one 1e3-1e4"}},
    {"torsion_bar_damping",
     "N·m·s/rad",
     &SteeringColumnSpec::torsion_bar_damping,
     {0.0, 50.0, "a column's damping is a fraction of a N·m·s/rad to a few", true}},
    {"rack_friction",
     "N",
     &SteeringColumnSpec::rack_friction,
     {0.0, 5000.0, "a rack's friction is a few hundred newtons", true}},
    {"power_assist_gain",
     "",
     &SteeringColumnSpec::power_assist_gain,
     {0.0, 20.0, "hydraulic and electric assists boost the driver's torque 2-10 times (0: none)",
      true}},
}};

inline constexpr std::array<NumberField<TyreSpec>, 10> kTyre{{
    {"unloaded_radius",
     "m",
     &TyreSpec::unloaded_radius,
     {0.1, 1.5, "from a kart's tyre to a mining truck's"}},
    {"vertical_stiffness",
     "N/m",
     &TyreSpec::vertical_stiffness,
     {1e4, 1e7, "car tyres have 1.5e5-3e5 N/m, truck tyres up to 2e6"}},
    {"vertical_damping",
     "N·s/m",
     &TyreSpec::vertical_damping,
     {0.0, 1e5, "a tyre's damping is a few hundred N·s/m"}},
    {"nominal_load",
     "N",
     &TyreSpec::nominal_load,
     {100.0, 2e5, "a wheel carries from a kart's 100 N to a truck's tens of kN"}},
    {"cornering_stiffness",
     "N/rad",
     &TyreSpec::cornering_stiffness,
     {1e3, 2e6, "car tyres have 3e4-1.5e5 N/rad at their nominal load"}},
    {"friction_coefficient",
     "",
     &TyreSpec::friction_coefficient,
     {0.05, 3.0, "from ice (0.05) to a racing slick (about 2)"}},
    {"camber_stiffness",
     "N/rad",
     &TyreSpec::camber_stiffness,
     {0.0, 1e6, "camber thrust is a tenth of the cornering stiffness or less"}},
    {"pneumatic_trail",
     "m",
     &TyreSpec::pneumatic_trail,
     {0.0, 0.3, "the trail is a fraction of the contact patch's length"}},
    {"rolling_resistance",
     "",
     &TyreSpec::rolling_resistance,
     {0.0, 0.3, "from a truck tyre on steel (0.005) to a tyre in sand (0.3)"}},
    {"longitudinal_stiffness",
     "N",
     &TyreSpec::longitudinal_stiffness,
     {1e3, 1e7, "car tyres have 5e4-2e5 N per unit slip ratio"}},
}};

}  // namespace steercal::fields

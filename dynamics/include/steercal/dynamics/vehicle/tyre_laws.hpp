#pragma once
// The registry of tyre laws. A tyre law is a type with
//   static constexpr const char* kName;  // as a vehicle file names it
//   template <typename T> TyreForces<T> forces(LongitudinalMode, centre, spin axis s,
//       centre velocity, carrier angular velocity, spin rate, patch deflection) const;
//       // ground frame; the patch's longitudinal deflection is slip mode's state
//   double radialEnergy(double deflection) const;  // its radial spring's energy, Δ > 0
// and the tyre element (tyre.hpp) holds one in a std::variant: a visit, not a virtual
// call, per evaluation, and the law stays templated on the scalar. Adding a law: its own
// file, its parameters in the vehicle file's schema, and an alternative and a case here.

#include <variant>

#include "steercal/dynamics/vehicle/tyre_fiala.hpp"

namespace steercal::dynamics {

using TyreLaw = std::variant<FialaTyreLaw>;

/// The law a vehicle file's tyre section describes (its parameters are the Fiala law's).
inline TyreLaw tyreLawFor(const TyreSpec& spec) {
  return FialaTyreLaw{spec};
}

inline const char* tyreLawName(const TyreLaw& law) {
  return std::visit([](const auto& l) { return std::decay_t<decltype(l)>::kName; }, law);
}

}  // namespace steercal::dynamics

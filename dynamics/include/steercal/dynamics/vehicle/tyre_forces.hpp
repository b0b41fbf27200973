#pragma once
// What a tyre law gives (tyre_laws.hpp lists the laws): the forces of one tyre in the ground
// frame with the quantities they came from, and their wrench on the wheel.
//
// Frames: the road is z = 0 of the ground frame, normal n = +z. The heading frame of a wheel
// has x = normalize(s × n) (forward), y = n × x (left) and z = n, with s the unit spin axis
// (pointing left on both sides).

#include "steercal/common/enum_names.hpp"
#include "steercal/dynamics/mbs/force_element.hpp"

namespace steercal::dynamics {

enum class LongitudinalMode { Rolling, Slip };
inline constexpr EnumNames<LongitudinalMode, 2> kLongitudinalModeNames{
    {{"rolling", LongitudinalMode::Rolling}, {"slip", LongitudinalMode::Slip}}};

/// Forces of one tyre, ground frame, and the quantities they came from.
template <typename T>
struct TyreForces {
  Vector3<T> contact, centre;       // contact point on the road, wheel centre
  Vector3<T> spin_axis;             // s, unit
  Vector3<T> heading_x, heading_y;  // heading frame (z is the road normal)
  T deflection = T(0.0), fz = T(0.0), fx = T(0.0), fy = T(0.0), fy_slip = T(0.0), mz = T(0.0);
  T slip_angle = T(0.0), camber = T(0.0), vx = T(0.0);
  T patch_deflection_rate = T(0.0);  // slip mode: u̇ of the contact patch's deflection, m/s
};

/// The tyre's force and its moment about `point`, ground frame: Fz, Fy (and Fx in slip
/// mode) at the contact point, the rolling-mode Fx at the wheel centre, and Mz about n
/// with its component along the spin axis s removed: the aligning moment is the pneumatic
/// trail's lever on the side force, which has no moment about s, so a cambered wheel's
/// spin gets none of it.
template <typename T>
void tyreWrench(const TyreForces<T>& f, LongitudinalMode mode, const Vector3<T>& point,
                Vector3<T>& force, Vector3<T>& torque) {
  const Vector3<T> n = Vector3<T>::UnitZ();
  Vector3<T> at_contact = f.fz * n + f.fy * f.heading_y;
  Vector3<T> at_centre = Vector3<T>::Zero();
  if (mode == LongitudinalMode::Rolling)
    at_centre = f.fx * f.heading_x;
  else
    at_contact += f.fx * f.heading_x;
  force = at_contact + at_centre;
  torque = (f.contact - point).cross(at_contact) + (f.centre - point).cross(at_centre) +
           f.mz * (n - f.spin_axis * f.spin_axis.dot(n));
}

}  // namespace steercal::dynamics

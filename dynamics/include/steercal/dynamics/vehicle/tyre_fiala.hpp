#pragma once
// The Fiala tyre law of docs/forces.md (paper §5 and its reference 2), today's only tyre law
// (tyre_laws.hpp).
//
// Frames as in tyre_forces.hpp. The contact point is the lowest point of the wheel disc
// of unloaded radius R0; the tyre forces act at its projection onto the road, except the
// rolling-mode longitudinal force, which acts at the wheel centre.
//
//   Fz = k·Δ + c·Δ̇ for penetration Δ > 0 (never pulling), else 0;
//   α = atan2(v_y, √(v_x² + v_α²)), with (v_x, v_y) the contact point's velocity as fixed
//       to the wheel carrier (the spin excluded), heading axes;
//   Fy = −Cα·a + Cα²/(3μFz)·|a|·a − Cα³/(27μ²Fz²)·a³ with a = tan α, while |α| < α_sl =
//       atan(3μFz/Cα); beyond, −μFz·sign α  (the Fiala/DADS cubic);
//   Cα(Fz) = Cα,nom·sin(2·atan(Fz/(2·Fz,nom)))/sin(2·atan(0.5));
//   camber thrust C_γ·ε·Fz/Fz,nom along y, ε the wheel plane's lean toward +y;
//   Mz = −t_p(α)·Fy,slip, t_p falling linearly from t_p0 at α = 0 to 0 at α_sl;
//   rolling mode: Fx = −f_r·Fz·v_x/√(v_x² + v_ε²) along x at the wheel centre;
//   slip mode, transient (Pacejka's single-contact-point model, docs/forces.md): the contact
//       patch's longitudinal deflection u is a state, u̇ = (ω·R_e − v_x) − |v_x|·u/σ_κ, and
//       Fx = Cκ(Fz)·u/σ_κ, plus a damping on the slip velocity that fades out by v_low;
//       (Fx, Fy) held inside the friction ellipse of radius μFz, at the contact point. At
//       speed u settles at σ_κ·κ, κ = (ω·R_e − v_x)/|v_x|, the steady slip law; at rest the
//       patch is a spring Cκ/σ_κ, so a braked or driven wheel at standstill is not stiff.
// Deviations from the plain law (docs/forces.md), all for tyres in the air or at rest: camber
// thrust scales with Fz/Fz,nom (C_γ is its value at nominal load) so a wheel in the air has none;
// sign(v_x) is smoothed over v_ε = 0.1 m/s; and the slip angle's denominator has a floor v_α = 0.5
// m/s, because the plain atan2(v_y, |v_x|) jumps to ±90° at standstill and flips the side force
// between ±μFz (a parked car would skid). At 100 km/h the floor changes α by 0.016 %, at
// 40 km/h by 0.1 %.

#include <cmath>

#include "steercal/dynamics/vehicle/tyre_forces.hpp"
#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal::dynamics {

/// The tyre law alone, from the wheel's state in the ground frame: its centre, unit spin
/// axis s, centre velocity, the carrier's angular velocity (the wheel's, spin excluded) and
/// the spin rate about s. Shared with the Simbody peer model, so both use the same law.
/// In slip mode the contact patch's longitudinal deflection u, m, is the tyre's state, and
/// the result holds its rate u̇ (patch_deflection_rate).
template <typename T>
TyreForces<T> tyreForces(const TyreSpec& spec, LongitudinalMode mode, const Vector3<T>& centre,
                         const Vector3<T>& s, const Vector3<T>& centre_velocity,
                         const Vector3<T>& carrier_omega, const T& spin_rate,
                         const T& patch_deflection = T(0.0)) {
  using std::abs;
  using std::atan;
  using std::atan2;
  using std::sin;
  using std::sqrt;
  using std::tan;
  constexpr double kRestSpeed = 0.1;             // m/s, smoothing of sign(v_x)
  constexpr double kLowSpeed = 3.0;              // m/s, v_low: the patch's damping fades out by it
  constexpr double kLowSpeedDampingTime = 8e-3;  // s: damping over the patch's stiffness
  constexpr double kSlipAngleSpeed = 0.5;        // m/s, v_α
  constexpr double kContactDampingDepth = 1e-3;  // m
  constexpr double kAirborneRelaxTime = 0.01;    // s: a patch off the road lets go
  const Vector3<T> n = Vector3<T>::UnitZ();
  TyreForces<T> f;
  f.centre = centre;
  f.spin_axis = s;
  // Down the wheel plane, towards the road.
  Vector3<T> down = s * s.dot(n) - n;
  down /= down.norm();
  const Vector3<T> lowest = centre + T(spec.unloaded_radius) * down;
  f.heading_x = s.cross(n);
  f.heading_x /= f.heading_x.norm();
  f.heading_y = n.cross(f.heading_x);
  f.contact = lowest;
  f.contact.z() = T(0.0);
  f.deflection = -lowest.z();
  const Vector3<T> v = centre_velocity + carrier_omega.cross(f.contact - centre);
  f.vx = f.heading_x.dot(v);
  const T vy = f.heading_y.dot(v);
  f.camber = atan2(-s.dot(n), sqrt(T(1.0) - s.dot(n) * s.dot(n)));
  // Off the road (in the air, or unloaded), the patch's deflection relaxes to nothing.
  f.patch_deflection_rate = -patch_deflection / T(kAirborneRelaxTime);
  if (!(f.deflection > T(0.0))) return f;  // in the air
  const T penetration_rate = -v.dot(n);
  // The damping rises over the first millimetre of deflection, so that a wheel that lifted
  // off lands without a step in force (docs/forces.md).
  const T damping_share =
      f.deflection < T(kContactDampingDepth) ? f.deflection / T(kContactDampingDepth) : T(1.0);
  f.fz = T(spec.vertical_stiffness) * f.deflection +
         T(spec.vertical_damping) * damping_share * penetration_rate;
  if (!(f.fz > T(0.0))) {
    f.fz = T(0.0);
    return f;
  }
  const T mu_fz = T(spec.friction_coefficient) * f.fz;
  const T c_alpha = T(spec.cornering_stiffness) *
                    sin(T(2.0) * atan(f.fz / T(2.0 * spec.nominal_load))) /
                    std::sin(2.0 * std::atan(0.5));
  f.slip_angle = atan2(vy, sqrt(f.vx * f.vx + T(kSlipAngleSpeed * kSlipAngleSpeed)));
  const T sliding_angle = atan(T(3.0) * mu_fz / c_alpha);
  if (abs(f.slip_angle) < sliding_angle) {
    const T a = tan(f.slip_angle);
    f.fy_slip = -c_alpha * a + c_alpha * c_alpha / (T(3.0) * mu_fz) * abs(a) * a -
                c_alpha * c_alpha * c_alpha / (T(27.0) * mu_fz * mu_fz) * a * a * a;
    f.mz = -T(spec.pneumatic_trail) * (T(1.0) - abs(f.slip_angle) / sliding_angle) * f.fy_slip;
  } else {
    f.fy_slip = f.slip_angle > T(0.0) ? T(-1.0) * mu_fz : mu_fz;
  }
  f.fy = f.fy_slip + T(spec.camber_stiffness) * f.camber * f.fz / T(spec.nominal_load);
  if (mode == LongitudinalMode::Rolling) {
    f.fx =
        -T(spec.rolling_resistance) * f.fz * f.vx / sqrt(f.vx * f.vx + T(kRestSpeed * kRestSpeed));
  } else {
    using std::cos;
    const T rolling_radius = T(spec.unloaded_radius) - f.deflection;
    const T slip_velocity = spin_rate * rolling_radius - f.vx;  // positive when driven
    const T c_kappa = T(spec.longitudinal_stiffness) * f.fz / T(spec.nominal_load);
    const T sigma = T(spec.longitudinal_relaxation_length.value_or(0.0));
    const T patch_stiffness = c_kappa / sigma;
    // Below v_low the relaxation no longer damps the patch (|v_x|/σ → 0): a damping on the
    // slip velocity, fading out as ½(1 + cos(π|v_x|/v_low)), keeps a wheel at rest from
    // ringing on it (Pacejka's low-speed correction).
    const T fade = abs(f.vx) < T(kLowSpeed)
                       ? T(0.5) * (T(1.0) + cos(T(M_PI) * abs(f.vx) / T(kLowSpeed)))
                       : T(0.0);
    f.fx = patch_stiffness * patch_deflection +
           fade * patch_stiffness * T(kLowSpeedDampingTime) * slip_velocity;
    f.patch_deflection_rate = slip_velocity - abs(f.vx) * patch_deflection / sigma;
    // A patch that slides deflects no further: u stays within the deflection at which the
    // patch alone would carry μFz, so that it lets go at once when the slip reverses.
    if (abs(patch_stiffness * patch_deflection) >= mu_fz &&
        patch_deflection * f.patch_deflection_rate > T(0.0))
      f.patch_deflection_rate = T(0.0);
    const T total = sqrt(f.fx * f.fx + f.fy * f.fy);
    if (total > mu_fz) {
      f.fx *= mu_fz / total;
      f.fy *= mu_fz / total;
    }
  }
  return f;
}

/// The law as a tyre law of tyre_laws.hpp: the vehicle file's tyre parameters.
struct FialaTyreLaw {
  static constexpr const char* kName = "fiala";
  TyreSpec spec;

  template <typename T>
  TyreForces<T> forces(LongitudinalMode mode, const Vector3<T>& centre, const Vector3<T>& s,
                       const Vector3<T>& centre_velocity, const Vector3<T>& carrier_omega,
                       const T& spin_rate, const T& patch_deflection) const {
    return tyreForces(spec, mode, centre, s, centre_velocity, carrier_omega, spin_rate,
                      patch_deflection);
  }
  /// The radial spring's energy at a deflection Δ > 0, ½·k·Δ².
  double radialEnergy(double deflection) const {
    return 0.5 * spec.vertical_stiffness * deflection * deflection;
  }
};

}  // namespace steercal::dynamics

#pragma once
// Steering- and camber-angle functions of the real-time model (paper §4, docs/fit.md).
//
// Every form is a polynomial in the wheel height z [m], the rack displacement r [m] and the
// roll φ [rad], written as a list of monomials c·z^i·r^j·φ^k with the paper's coefficient
// names, plus, for eq. 19, the speed-dependent correction term:
//
//   eq. 19:  δ = a0 + a1 z + a2 z² + a3 z³ + (b0 + b1 z + b2 z²)·r − C_r(V)·g(r)
//            C_r(V) = c0 + c1 V + c2 V² + c3 V³,
//            g(r) = sign(r)·|r|·(1 − e^{−|r|/r0})   (odd; docs/fit.md), or the paper's literal
//            g(r) = r·(1 − e^{−r/r0}), valid for r ≥ 0 only.
//   eq. 20:  δ = Σ_j a_j(φ) z^j (j ≤ 3) + Σ_j b_j(φ) z^j r (j ≤ 2),
//            a_j(φ) = p_j0 + p_j1 φ + p_j2 φ², b_j(φ) = q_j0 + q_j1 φ + q_j2 φ²  (21 coefficients).
//            With degree n > 1 in r, the terms r^m (2 ≤ m ≤ n) carry their own quadratics
//            in z and φ, named s{m}_{j}{k}.
//   poly:    Σ c_z{i}r{j}phi{k} z^i r^j φ^k over i ≤ dz, j ≤ dr, k ≤ dφ.
//
// and one piecewise form, for functions of (z, r) that no global polynomial follows over the
// whole travel (Model 4k's chassis-frame path, docs/fit.md):
//
//   bspline: Σ_ij c_ij B_i(z) B_j(r), cubic B-splines on uniform knots over each span.
//
// Evaluation of a value and its gradient allocates nothing: Model 4 calls it in its
// right-hand side. Calls outside the validity ranges are allowed and counted.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "steercal/common/enum_names.hpp"

namespace steercal::fit {

enum class Form { Eq19, Eq20, Poly, Spline };
/// What a function gives: the steer angle δ or the camber γ (rad), or, for Model 4k, one
/// coordinate of the wheel centre in the chassis frame (m).
enum class Target { Delta, Gamma, WheelCentreX, WheelCentreY, WheelCentreZ };
enum class Frame { Road, Chassis };

inline constexpr EnumNames<Form, 4> kFormNames{
    {{"eq19", Form::Eq19}, {"eq20", Form::Eq20}, {"poly", Form::Poly}, {"bspline", Form::Spline}}};
inline constexpr EnumNames<Target, 5> kTargetNames{{{"delta", Target::Delta},
                                                    {"gamma", Target::Gamma},
                                                    {"wc_x", Target::WheelCentreX},
                                                    {"wc_y", Target::WheelCentreY},
                                                    {"wc_z", Target::WheelCentreZ}}};
inline constexpr EnumNames<Frame, 2> kFrameNames{
    {{"road", Frame::Road}, {"chassis", Frame::Chassis}}};

const char* formName(Form form);
const char* targetName(Target target);
/// True for δ and γ (rad); false for the wheel centre's coordinates (m).
constexpr bool isAngle(Target target) {
  return target == Target::Delta || target == Target::Gamma;
}
/// Which coordinate of the wheel centre a WheelCentre target is (0 for x).
constexpr int wheelCentreAxis(Target target) {
  return static_cast<int>(target) - static_cast<int>(Target::WheelCentreX);
}
const char* frameName(Frame frame);

/// Highest exponent any variable may have; sizes the allocation-free power tables.
inline constexpr int kMaxDegree = 8;

struct Monomial {
  std::uint8_t z = 0, r = 0, phi = 0;
  std::string name;  // the paper's name, e.g. "p21"
};

/// The monomials of a form. `degree_r` applies to eq. 20 (≥ 1) and to poly; `degree_z` and
/// `degree_phi` to poly only. Throws std::invalid_argument for degrees out of range.
struct FormDegrees {
  int z = 3, r = 1, phi = 2;
};
std::vector<Monomial> formMonomials(Form form, const FormDegrees& degrees);

struct Range {
  double min = 0.0, max = 0.0;
  bool contains(double x) const { return x >= min && x <= max; }
};

/// C_r(V)·g(r), the correction term of eq. 19 (docs/calibration.md). Zero until tuning fits c.
struct Correction {
  std::array<double, 4> c{};  // c0..c3 of C_r(V), rad/m
  double r0 = 1e-3;           // m
  bool literal = false;       // the paper's printed form, r ≥ 0 only
  // m/s: the speeds `crv` fitted the cubic over; beyond them C_r(V) is extrapolated, which
  // `covers` reports. Unset in files written before it was recorded.
  std::optional<Range> speeds;
  double speedFactor(double speed) const {
    return c[0] + speed * (c[1] + speed * (c[2] + speed * c[3]));
  }
  bool active() const { return c[0] != 0.0 || c[1] != 0.0 || c[2] != 0.0 || c[3] != 0.0; }
};

/// The uniform knots of the bspline form: each span cut into equal intervals, with three more
/// knots beyond each end, so that each axis has intervals + 3 cubic basis functions and
/// every point of the span lies under four of them. Beyond the span the end pieces extend.
///
/// The cells between knots that held samples are recorded: a sweep leaves holes where the
/// linkage cannot be assembled (the tie rod beyond its reach), and there the spline is only
/// the smoothing's continuation of the cells beside, which `covers` reports.
struct SplineKnots {
  Range z, r;  // m
  int z_intervals = 1, r_intervals = 1;
  /// 1 for a cell that held a sample, 0 for a hole; z-major, z_intervals × r_intervals.
  /// Empty: every cell held one.
  std::vector<std::uint8_t> sampled_cells;
  int zBasisCount() const { return z_intervals + 3; }
  int rBasisCount() const { return r_intervals + 3; }
  std::size_t coefficientCount() const {
    return static_cast<std::size_t>(zBasisCount()) * static_cast<std::size_t>(rBasisCount());
  }
  std::size_t cellCount() const {
    return static_cast<std::size_t>(z_intervals) * static_cast<std::size_t>(r_intervals);
  }
  /// The cell (z-major index) that holds (z, r); beyond the span, the nearest one.
  std::size_t cellOf(double z_value, double r_value) const;
  /// False for a point in a cell without samples.
  bool sampledAt(double z_value, double r_value) const {
    return sampled_cells.empty() || sampled_cells[cellOf(z_value, r_value)] != 0;
  }
};
/// Most intervals on one axis: a sweep has tens of values per axis, and each interval needs
/// some of them.
inline constexpr int kMaxSplineIntervals = 64;
/// Throws std::invalid_argument unless both spans are non-empty, the interval counts lie in
/// 1..kMaxSplineIntervals and the sampled cells are none or one flag per cell.
void requireValidKnots(const SplineKnots& knots);

struct ValueAndGradient {
  double value = 0.0;
  double d_dz = 0.0, d_dr = 0.0, d_dphi = 0.0;
};

/// The value, the gradient and the (symmetric) Hessian in (z, r, φ).
struct ValueGradientHessian : ValueAndGradient {
  double d_dz_dz = 0.0, d_dz_dr = 0.0, d_dz_dphi = 0.0, d_dr_dr = 0.0, d_dr_dphi = 0.0,
         d_dphi_dphi = 0.0;
  /// vᵀ·H·v along v = (ż, ṙ, φ̇): the second time derivative at zero accelerations.
  double alongTwice(double dz, double dr, double dphi) const {
    return d_dz_dz * dz * dz + d_dr_dr * dr * dr + d_dphi_dphi * dphi * dphi +
           2.0 * (d_dz_dr * dz * dr + d_dz_dphi * dz * dphi + d_dr_dphi * dr * dphi);
  }
};

class SteeringFunction {
 public:
  SteeringFunction() = default;
  SteeringFunction(Form form, FormDegrees degrees, std::vector<double> coefficients,
                   Correction correction = {});
  /// The bspline form; coefficient c_ij at index i·rBasisCount() + j (z-major).
  SteeringFunction(SplineKnots knots, std::vector<double> coefficients);

  Form form() const { return form_; }
  const FormDegrees& degrees() const { return degrees_; }
  /// The monomials of a polynomial form; empty for bspline.
  const std::vector<Monomial>& monomials() const { return monomials_; }
  /// The knots of the bspline form (unused by the others).
  const SplineKnots& knots() const { return knots_; }
  const std::vector<double>& coefficients() const { return coefficients_; }
  const Correction& correction() const { return correction_; }
  Correction& correction() { return correction_; }
  /// True when some monomial has a power of φ (eq. 19 has none).
  bool dependsOnRoll() const { return depends_on_roll_; }

  /// Validity ranges; φ's is unset for functions that do not depend on roll.
  Range z_range, r_range;
  std::optional<Range> phi_range;

  /// Value and partial derivatives at (z, r, φ) and speed V [m/s].
  ValueAndGradient evaluate(double z, double r, double phi, double speed = 0.0) const;
  /// With the second partial derivatives too (Model 4's bias accelerations).
  ValueGradientHessian evaluateWithHessian(double z, double r, double phi,
                                           double speed = 0.0) const;
  double value(double z, double r, double phi, double speed = 0.0) const {
    return evaluate(z, r, phi, speed).value;
  }

  /// True when (z, r, φ) lies within the validity ranges, in a bspline's cell that held
  /// samples, and, for an active C_r(V) correction that records its fitted speeds, V within
  /// them: beyond, the function or the cubic in V is extrapolated. Model 4's runs check it
  /// at each output step.
  bool covers(double z, double r, double phi, double speed) const;

 private:
  Form form_ = Form::Poly;
  FormDegrees degrees_;
  std::vector<Monomial> monomials_;
  std::vector<double> coefficients_;
  Correction correction_;
  bool depends_on_roll_ = false;
  SplineKnots knots_;
  template <bool kHessian>
  void horner(double z, double r, double phi, double speed, ValueGradientHessian& out) const;
  template <bool kHessian>
  void spline(double z, double r, ValueGradientHessian& out) const;
  template <bool kHessian>
  ValueGradientHessian evaluated(double z, double r, double phi, double speed) const;
  // The coefficients as a dense (r, z, φ) tensor, zero where a form has no term, for
  // nested Horner evaluation: index (j·nz + i)·nφ + k for z^i r^j φ^k.
  int nz_ = 1, nr_ = 1, nphi_ = 1;
  std::vector<double> dense_;
};

/// The function of the other wheel of a car symmetric in y (docs/fit.md):
/// δ_R(z, r, φ) = −δ_L(z, −r, −φ) and γ_R(z, r, φ) = γ_L(z, −r, −φ); of the wheel centre, y
/// changes sign as δ does and x and z do not. Validity ranges of r and φ are mirrored too, and a
/// bspline's r knots (its coefficients in r reversed). Eq. 19's correction term is odd in r, so
/// it carries over for δ.
SteeringFunction mirroredAcrossCentreline(const SteeringFunction& function, Target target);

}  // namespace steercal::fit

#include "steercal/fit/steering_function.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace steercal::fit {
namespace {

std::string digits(int a, int b) {
  return std::to_string(a) + std::to_string(b);
}

void requireDegree(const char* what, int degree, int min) {
  if (degree < min || degree > kMaxDegree)
    throw std::invalid_argument(std::string("degree in ") + what + " must be between " +
                                std::to_string(min) + " and " + std::to_string(kMaxDegree) +
                                ", got " + std::to_string(degree));
}

Monomial monomial(int z, int r, int phi, std::string name) {
  return {static_cast<std::uint8_t>(z), static_cast<std::uint8_t>(r),
          static_cast<std::uint8_t>(phi), std::move(name)};
}

/// The interval of `span` cut in `intervals` that holds x; beyond the span (or at its upper
/// end), the end one; for a NaN, the first.
int intervalOf(const Range& span, int intervals, double x) {
  const double u = (x - span.min) / ((span.max - span.min) / intervals);
  return u >= 1.0 ? std::min(static_cast<int>(std::min(u, 1e9)), intervals - 1) : 0;
}

/// The four uniform cubic B-splines that are non-zero at x, the first of them, and their
/// first and second derivatives in x (docs/fit.md, "bspline").
struct AxisBasis {
  int first = 0;
  double value[4], slope[4], curvature[4];
};

AxisBasis axisBasis(const Range& span, int intervals, double x) {
  const double h = (span.max - span.min) / intervals;
  const double u = (x - span.min) / h;
  AxisBasis b;
  // Beyond the span the end interval's cubic pieces extend; a NaN stays NaN.
  b.first = intervalOf(span, intervals, x);
  const double t = u - b.first, s = 1.0 - t;
  b.value[0] = s * s * s / 6.0;
  b.value[1] = (3.0 * t * t * t - 6.0 * t * t + 4.0) / 6.0;
  b.value[2] = (-3.0 * t * t * t + 3.0 * t * t + 3.0 * t + 1.0) / 6.0;
  b.value[3] = t * t * t / 6.0;
  b.slope[0] = -s * s / (2.0 * h);
  b.slope[1] = (3.0 * t * t - 4.0 * t) / (2.0 * h);
  b.slope[2] = (-3.0 * t * t + 2.0 * t + 1.0) / (2.0 * h);
  b.slope[3] = t * t / (2.0 * h);
  b.curvature[0] = s / (h * h);
  b.curvature[1] = (3.0 * t - 2.0) / (h * h);
  b.curvature[2] = (1.0 - 3.0 * t) / (h * h);
  b.curvature[3] = t / (h * h);
  return b;
}

}  // namespace

std::size_t SplineKnots::cellOf(double z_value, double r_value) const {
  // A point within rounding of a knot belongs to the cell above it, as a sweep's grid value
  // on a knot line does however it was computed.
  const auto cell = [](const Range& span, int intervals, double x) {
    const double h = (span.max - span.min) / intervals;
    return intervalOf(span, intervals, x + 1e-9 * h);
  };
  return static_cast<std::size_t>(cell(z, z_intervals, z_value) * r_intervals +
                                  cell(r, r_intervals, r_value));
}

void requireValidKnots(const SplineKnots& k) {
  for (const auto& [axis, span, intervals] :
       {std::tuple{"z", &k.z, k.z_intervals}, {"r", &k.r, k.r_intervals}}) {
    if (!(span->min < span->max) || !std::isfinite(span->max - span->min))
      throw std::invalid_argument(std::string("the bspline's ") + axis +
                                  " knots need a finite span with min < max");
    if (intervals < 1 || intervals > kMaxSplineIntervals)
      throw std::invalid_argument(std::string("the bspline's intervals in ") + axis +
                                  " must be between 1 and " + std::to_string(kMaxSplineIntervals) +
                                  ", got " + std::to_string(intervals));
  }
  if (!k.sampled_cells.empty() && k.sampled_cells.size() != k.cellCount())
    throw std::invalid_argument("the bspline's sampled cells must be one flag per cell, " +
                                std::to_string(k.cellCount()) + ", got " +
                                std::to_string(k.sampled_cells.size()));
}

const char* formName(Form form) {
  return enumName(kFormNames, form).data();
}
const char* targetName(Target target) {
  return enumName(kTargetNames, target).data();
}
const char* frameName(Frame frame) {
  return enumName(kFrameNames, frame).data();
}

std::vector<Monomial> formMonomials(Form form, const FormDegrees& d) {
  std::vector<Monomial> terms;
  switch (form) {
    case Form::Eq19:
      for (int j = 0; j <= 3; ++j) terms.push_back(monomial(j, 0, 0, "a" + std::to_string(j)));
      for (int j = 0; j <= 2; ++j) terms.push_back(monomial(j, 1, 0, "b" + std::to_string(j)));
      break;
    case Form::Eq20:
      requireDegree("r", d.r, 1);
      for (int j = 0; j <= 3; ++j)
        for (int k = 0; k <= 2; ++k) terms.push_back(monomial(j, 0, k, "p" + digits(j, k)));
      for (int j = 0; j <= 2; ++j)
        for (int k = 0; k <= 2; ++k) terms.push_back(monomial(j, 1, k, "q" + digits(j, k)));
      for (int m = 2; m <= d.r; ++m)
        for (int j = 0; j <= 2; ++j)
          for (int k = 0; k <= 2; ++k)
            terms.push_back(monomial(j, m, k, "s" + std::to_string(m) + "_" + digits(j, k)));
      break;
    case Form::Poly:
      requireDegree("z", d.z, 0);
      requireDegree("r", d.r, 0);
      requireDegree("phi", d.phi, 0);
      for (int i = 0; i <= d.z; ++i)
        for (int j = 0; j <= d.r; ++j)
          for (int k = 0; k <= d.phi; ++k)
            terms.push_back(monomial(
                i, j, k,
                "c_z" + std::to_string(i) + "r" + std::to_string(j) + "phi" + std::to_string(k)));
      break;
    case Form::Spline:
      throw std::invalid_argument("the bspline form has knots, not monomials");
  }
  return terms;
}

SteeringFunction::SteeringFunction(Form form, FormDegrees degrees, std::vector<double> coefficients,
                                   Correction correction)
    : form_(form),
      // Only eq20's degree in r and poly's degrees are free; the rest follow from the form.
      degrees_(form == Form::Eq19   ? FormDegrees{3, 1, 0}
               : form == Form::Eq20 ? FormDegrees{3, degrees.r, 2}
                                    : degrees),
      monomials_(formMonomials(form, degrees)),
      coefficients_(std::move(coefficients)),
      correction_(correction) {
  if (coefficients_.size() != monomials_.size())
    throw std::invalid_argument(std::string(formName(form)) + " needs " +
                                std::to_string(monomials_.size()) + " coefficients, got " +
                                std::to_string(coefficients_.size()));
  for (const Monomial& m : monomials_) {
    nz_ = std::max(nz_, m.z + 1);
    nr_ = std::max(nr_, m.r + 1);
    nphi_ = std::max(nphi_, m.phi + 1);
  }
  depends_on_roll_ = nphi_ > 1;
  dense_.assign(static_cast<std::size_t>(nz_ * nr_ * nphi_), 0.0);
  for (std::size_t t = 0; t < monomials_.size(); ++t) {
    const Monomial& m = monomials_[t];
    dense_[static_cast<std::size_t>((m.r * nz_ + m.z) * nphi_ + m.phi)] = coefficients_[t];
  }
  // eq19's own term, which tuning may also give eq20's δ (docs/calibration.md).
  if (form != Form::Eq19 && form != Form::Eq20 && correction_.active())
    throw std::invalid_argument("the C_r(V) correction term belongs to eq19 and eq20 only");
}

SteeringFunction::SteeringFunction(SplineKnots knots, std::vector<double> coefficients)
    : form_(Form::Spline),
      degrees_{3, 3, 0},
      coefficients_(std::move(coefficients)),
      knots_(knots) {
  requireValidKnots(knots_);
  if (coefficients_.size() != knots_.coefficientCount())
    throw std::invalid_argument("bspline with " + std::to_string(knots_.z_intervals) + " x " +
                                std::to_string(knots_.r_intervals) + " intervals needs " +
                                std::to_string(knots_.coefficientCount()) + " coefficients, got " +
                                std::to_string(coefficients_.size()));
}

bool SteeringFunction::covers(double z, double r, double phi, double speed) const {
  return z_range.contains(z) && r_range.contains(r) && (!phi_range || phi_range->contains(phi)) &&
         (form_ != Form::Spline || knots_.sampledAt(z, r)) &&
         (!correction_.speeds || !correction_.active() || correction_.speeds->contains(speed));
}

template <bool kHessian>
void SteeringFunction::horner(double z, double r, double phi, double speed,
                              ValueGradientHessian& out) const {
  // Nested Horner over φ (innermost), z and r, carrying the partial derivatives: for
  // p = Σ a_k x^k, p'' ← p''·x + 2p', then p' ← p'·x + p, then p ← p·x + a_k (each update
  // reads the lower derivatives before theirs).
  const double* c = dense_.data();
  for (int j = nr_ - 1; j >= 0; --j) {
    // Σ_i z^i Σ_k c_ijk φ^k and its partials.
    double p = 0.0, p_z = 0.0, p_phi = 0.0, p_zz = 0.0, p_zphi = 0.0, p_phiphi = 0.0;
    for (int i = nz_ - 1; i >= 0; --i) {
      const double* row = c + (j * nz_ + i) * nphi_;
      double q = 0.0, q_phi = 0.0, q_phiphi = 0.0;
      for (int k = nphi_ - 1; k >= 0; --k) {
        if constexpr (kHessian) q_phiphi = q_phiphi * phi + 2.0 * q_phi;
        q_phi = q_phi * phi + q;
        q = q * phi + row[k];
      }
      if constexpr (kHessian) {
        p_zz = p_zz * z + 2.0 * p_z;
        p_zphi = p_zphi * z + p_phi;
        p_phiphi = p_phiphi * z + q_phiphi;
      }
      p_z = p_z * z + p;
      p = p * z + q;
      p_phi = p_phi * z + q_phi;
    }
    if constexpr (kHessian) {
      out.d_dr_dr = out.d_dr_dr * r + 2.0 * out.d_dr;
      out.d_dz_dr = out.d_dz_dr * r + out.d_dz;
      out.d_dr_dphi = out.d_dr_dphi * r + out.d_dphi;
      out.d_dz_dz = out.d_dz_dz * r + p_zz;
      out.d_dz_dphi = out.d_dz_dphi * r + p_zphi;
      out.d_dphi_dphi = out.d_dphi_dphi * r + p_phiphi;
    }
    out.d_dr = out.d_dr * r + out.value;
    out.value = out.value * r + p;
    out.d_dz = out.d_dz * r + p_z;
    out.d_dphi = out.d_dphi * r + p_phi;
  }
  if (correction_.active()) {
    // −C_r(V)·g(r); g is odd, or the literal r(1 − e^{−r/r0}) for r ≥ 0. With m = |r| (or r),
    // g' = (1 − e) + m·e/r0 and g'' = m'·e/r0·(2 − m/r0), e = e^{−m/r0}.
    const double cr = correction_.speedFactor(speed);
    const double magnitude = correction_.literal ? r : std::abs(r);
    const double decay = std::exp(-magnitude / correction_.r0);
    const double g = r * (1.0 - decay);
    const double dg = (1.0 - decay) + magnitude * decay / correction_.r0;
    out.value -= cr * g;
    out.d_dr -= cr * dg;
    if constexpr (kHessian) {
      const double magnitude_slope = correction_.literal || r >= 0.0 ? 1.0 : -1.0;
      out.d_dr_dr -=
          cr * magnitude_slope * decay / correction_.r0 * (2.0 - magnitude / correction_.r0);
    }
  }
}

template <bool kHessian>
void SteeringFunction::spline(double z, double r, ValueGradientHessian& out) const {
  // Σ_ab c_(i+a)(j+b) B_a(z) B_b(r) over the 4 × 4 basis functions non-zero at (z, r).
  const AxisBasis bz = axisBasis(knots_.z, knots_.z_intervals, z);
  const AxisBasis br = axisBasis(knots_.r, knots_.r_intervals, r);
  const int stride = knots_.rBasisCount();
  for (int a = 0; a < 4; ++a) {
    const double* row = coefficients_.data() + (bz.first + a) * stride + br.first;
    double sum = 0.0, sum_r = 0.0, sum_rr = 0.0;
    for (int b = 0; b < 4; ++b) {
      sum += row[b] * br.value[b];
      sum_r += row[b] * br.slope[b];
      if constexpr (kHessian) sum_rr += row[b] * br.curvature[b];
    }
    out.value += bz.value[a] * sum;
    out.d_dz += bz.slope[a] * sum;
    out.d_dr += bz.value[a] * sum_r;
    if constexpr (kHessian) {
      out.d_dz_dz += bz.curvature[a] * sum;
      out.d_dz_dr += bz.slope[a] * sum_r;
      out.d_dr_dr += bz.value[a] * sum_rr;
    }
  }
}

template <bool kHessian>
ValueGradientHessian SteeringFunction::evaluated(double z, double r, double phi,
                                                 double speed) const {
  ValueGradientHessian out;
  if (form_ == Form::Spline) {
    spline<kHessian>(z, r, out);
  } else {
    horner<kHessian>(z, r, phi, speed, out);
  }
  return out;
}

ValueAndGradient SteeringFunction::evaluate(double z, double r, double phi, double speed) const {
  return evaluated<false>(z, r, phi, speed);
}

ValueGradientHessian SteeringFunction::evaluateWithHessian(double z, double r, double phi,
                                                           double speed) const {
  return evaluated<true>(z, r, phi, speed);
}

namespace {

/// The bspline of the mirrored wheel: r ↦ −r reverses the uniform basis in r (basis j, centred
/// at r_min + (j − 1)h, becomes basis rBasisCount() − 1 − j of the mirrored span).
SteeringFunction mirroredSpline(const SteeringFunction& f, double sign) {
  SplineKnots knots = f.knots();
  knots.r = {-f.knots().r.max, -f.knots().r.min};
  const int nz = knots.zBasisCount(), nr = knots.rBasisCount();
  std::vector<double> coefficients(f.coefficients().size());
  for (int i = 0; i < nz; ++i)
    for (int j = 0; j < nr; ++j)
      coefficients[static_cast<std::size_t>(i * nr + j)] =
          sign * f.coefficients()[static_cast<std::size_t>(i * nr + (nr - 1 - j))];
  if (!knots.sampled_cells.empty())
    for (int i = 0; i < knots.z_intervals; ++i) {
      auto row = knots.sampled_cells.begin() + i * knots.r_intervals;
      std::reverse(row, row + knots.r_intervals);
    }
  SteeringFunction mirrored(knots, std::move(coefficients));
  mirrored.z_range = f.z_range;
  mirrored.r_range = {-f.r_range.max, -f.r_range.min};
  return mirrored;
}

}  // namespace

SteeringFunction mirroredAcrossCentreline(const SteeringFunction& f, Target target) {
  const double sign = target == Target::Delta || target == Target::WheelCentreY ? -1.0 : 1.0;
  if (f.form() == Form::Spline) return mirroredSpline(f, sign);
  std::vector<double> coefficients = f.coefficients();
  for (std::size_t k = 0; k < coefficients.size(); ++k) {
    const Monomial& m = f.monomials()[k];
    coefficients[k] *= sign * ((m.r + m.phi) % 2 == 0 ? 1.0 : -1.0);
  }
  Correction correction = f.correction();
  // The odd correction term mirrors onto itself for δ; for γ (even) or the literal form
  // (r ≥ 0 only) it has no mirror image of the same form.
  if (correction.active() && (target != Target::Delta || correction.literal))
    throw std::invalid_argument("this correction term has no mirror image of the same form");
  SteeringFunction mirrored(f.form(), f.degrees(), std::move(coefficients), correction);
  mirrored.z_range = f.z_range;
  mirrored.r_range = {-f.r_range.max, -f.r_range.min};
  if (f.phi_range) mirrored.phi_range = Range{-f.phi_range->max, -f.phi_range->min};
  return mirrored;
}

}  // namespace steercal::fit

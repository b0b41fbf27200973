#include "steercal/fit/steering_function.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

}  // namespace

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
  if (form != Form::Eq19 && correction_.active())
    throw std::invalid_argument("the C_r(V) correction term belongs to eq19 only");
}

bool SteeringFunction::covers(double z, double r, double phi, double speed) const {
  return z_range.contains(z) && r_range.contains(r) && (!phi_range || phi_range->contains(phi)) &&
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

ValueAndGradient SteeringFunction::evaluate(double z, double r, double phi, double speed) const {
  ValueGradientHessian out;
  horner<false>(z, r, phi, speed, out);
  return out;
}

ValueGradientHessian SteeringFunction::evaluateWithHessian(double z, double r, double phi,
                                                           double speed) const {
  ValueGradientHessian out;
  horner<true>(z, r, phi, speed, out);
  return out;
}

SteeringFunction mirroredAcrossCentreline(const SteeringFunction& f, Target target) {
  const double sign = target == Target::Delta || target == Target::WheelCentreY ? -1.0 : 1.0;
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

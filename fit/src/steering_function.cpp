#include "steercal/fit/steering_function.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace steercal::fit {
namespace {

std::string digits(int a, int b) { return std::to_string(a) + std::to_string(b); }

void requireDegree(const char* what, int degree, int min) {
  if (degree < min || degree > kMaxDegree)
    throw std::invalid_argument(std::string("degree in ") + what + " must be between " +
                                std::to_string(min) + " and " + std::to_string(kMaxDegree) +
                                ", got " + std::to_string(degree));
}

Monomial monomial(int z, int r, int phi, std::string name) {
  return {static_cast<std::uint8_t>(z), static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(phi),
          std::move(name)};
}

/// x^0 … x^n and their derivatives n·x^(n−1), without pow().
struct Powers {
  std::array<double, kMaxDegree + 1> value{};
  std::array<double, kMaxDegree + 1> derivative{};
  void fill(double x, int degree) {
    value[0] = 1.0;
    derivative[0] = 0.0;
    for (int k = 1; k <= degree; ++k) {
      value[static_cast<std::size_t>(k)] = value[static_cast<std::size_t>(k - 1)] * x;
      derivative[static_cast<std::size_t>(k)] = k * value[static_cast<std::size_t>(k - 1)];
    }
  }
};

}  // namespace

const char* formName(Form form) {
  switch (form) {
    case Form::Eq19: return "eq19";
    case Form::Eq20: return "eq20";
    case Form::Poly: return "poly";
  }
  return "?";
}
const char* targetName(Target target) { return target == Target::Delta ? "delta" : "gamma"; }
const char* frameName(Frame frame) { return frame == Frame::Road ? "road" : "chassis"; }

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
            terms.push_back(monomial(i, j, k, "c_z" + std::to_string(i) + "r" + std::to_string(j) +
                                                  "phi" + std::to_string(k)));
      break;
  }
  return terms;
}

SteeringFunction::SteeringFunction(Form form, FormDegrees degrees, std::vector<double> coefficients,
                                   Correction correction)
    : form_(form),
      degrees_(degrees),
      monomials_(formMonomials(form, degrees)),
      coefficients_(std::move(coefficients)),
      correction_(correction) {
  if (coefficients_.size() != monomials_.size())
    throw std::invalid_argument(std::string(formName(form)) + " needs " + std::to_string(monomials_.size()) +
                                " coefficients, got " + std::to_string(coefficients_.size()));
  for (const Monomial& m : monomials_) {
    max_power_z_ = std::max<int>(max_power_z_, m.z);
    max_power_r_ = std::max<int>(max_power_r_, m.r);
    max_power_phi_ = std::max<int>(max_power_phi_, m.phi);
  }
  depends_on_roll_ = max_power_phi_ > 0;
  if (form != Form::Eq19 && correction_.active())
    throw std::invalid_argument("the C_r(V) correction term belongs to eq19 only");
}

ValueAndGradient SteeringFunction::evaluate(double z, double r, double phi, double speed) const {
  if (!z_range.contains(z) || !r_range.contains(r) || (phi_range && !phi_range->contains(phi))) ++out_of_range_;
  Powers pz, pr, pphi;
  pz.fill(z, max_power_z_);
  pr.fill(r, max_power_r_);
  pphi.fill(phi, max_power_phi_);
  ValueAndGradient out;
  for (std::size_t t = 0; t < monomials_.size(); ++t) {
    const Monomial& m = monomials_[t];
    const double c = coefficients_[t];
    const double zi = pz.value[m.z], rj = pr.value[m.r], pk = pphi.value[m.phi];
    out.value += c * zi * rj * pk;
    out.d_dz += c * pz.derivative[m.z] * rj * pk;
    out.d_dr += c * zi * pr.derivative[m.r] * pk;
    out.d_dphi += c * zi * rj * pphi.derivative[m.phi];
  }
  if (correction_.active()) {
    // −C_r(V)·g(r); g is odd, or the literal r(1 − e^{−r/r0}) for r ≥ 0.
    const double cr = correction_.speedFactor(speed);
    const double magnitude = correction_.literal ? r : std::abs(r);
    const double decay = std::exp(-magnitude / correction_.r0);
    const double g = r * (1.0 - decay);
    const double dg = (1.0 - decay) + magnitude * decay / correction_.r0;
    out.value -= cr * g;
    out.d_dr -= cr * dg;
  }
  return out;
}

}  // namespace steercal::fit

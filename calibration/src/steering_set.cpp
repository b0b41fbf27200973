#include "steercal/calibration/steering_set.hpp"

#include "steercal/common/atomic_file.hpp"
#include "steercal/dynamics/vehicle/steering_files.hpp"

namespace steercal::calibration {
namespace {

fit::SteeringFunction edited(const fit::SteeringFunction& f, fit::Target target,
                             const CoefficientEdit& edit, const fit::Correction& correction) {
  std::vector<double> coefficients = f.coefficients();
  for (std::size_t k = 0; k < coefficients.size(); ++k)
    coefficients[k] = edit(target, f.monomials()[k], coefficients[k]);
  fit::SteeringFunction out(f.form(), f.degrees(), std::move(coefficients), correction);
  out.z_range = f.z_range;
  out.r_range = f.r_range;
  out.phi_range = f.phi_range;
  return out;
}

CoefficientEdit unchanged() {
  return [](fit::Target, const fit::Monomial&, double value) { return value; };
}

}  // namespace

SteeringSet CoefficientSet::functions() const {
  SteeringSet set;
  for (std::size_t s = 0; s < 2; ++s) {
    auto w = std::make_shared<dynamics::WheelSteeringFunctions>();
    w->delta = files[2 * s].function;
    w->gamma = files[2 * s + 1].function;
    w->frame = files[2 * s].frame;
    w->front_anti_roll_bar_stiffness = files[2 * s].front_anti_roll_bar_stiffness;
    set[s] = w;
  }
  return set;
}

CoefficientSet readCoefficientSet(const std::filesystem::path& prefix) {
  dynamics::loadSteeringFiles(prefix);  // the set's consistency checks, with their messages
  const auto names = dynamics::steeringFileNames(prefix);
  CoefficientSet set;
  for (std::size_t k = 0; k < 4; ++k) set.files[k] = fit::readCoefficientFile(names[k]);
  return set;
}

void writeCoefficientSet(const CoefficientSet& set, const std::filesystem::path& prefix) {
  const auto names = dynamics::steeringFileNames(prefix);
  OutputFileSet outputs;  // the four files of a set change together
  for (std::size_t k = 0; k < 4; ++k)
    outputs.add(names[k]) << fit::checkedCoefficientFileText(set.files[k], names[k]);
  outputs.commit();
}

SteeringSet editedSet(const SteeringSet& set, const CoefficientEdit& edit) {
  SteeringSet out;
  for (std::size_t s = 0; s < 2; ++s) {
    auto w = std::make_shared<dynamics::WheelSteeringFunctions>(*set[s]);
    w->delta = edited(set[s]->delta, fit::Target::Delta, edit, set[s]->delta.correction());
    w->gamma = edited(set[s]->gamma, fit::Target::Gamma, edit, set[s]->gamma.correction());
    out[s] = w;
  }
  return out;
}

SteeringSet withCorrection(const SteeringSet& set, const std::array<double, 4>& c) {
  SteeringSet out;
  for (std::size_t s = 0; s < 2; ++s) {
    auto w = std::make_shared<dynamics::WheelSteeringFunctions>(*set[s]);
    fit::Correction correction = set[s]->delta.correction();
    correction.c = c;
    w->delta = edited(set[s]->delta, fit::Target::Delta, unchanged(), correction);
    out[s] = w;
  }
  return out;
}

SteeringSet copied(const SteeringSet& set) {
  SteeringSet out;
  for (std::size_t s = 0; s < 2; ++s)
    out[s] = std::make_shared<dynamics::WheelSteeringFunctions>(*set[s]);
  return out;
}

}  // namespace steercal::calibration

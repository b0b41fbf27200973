#pragma once
// What one evaluation of the equations of motion reads besides t, q and q̇. The caller
// owns both parts and passes them with every evaluation, so nothing in the model or its
// elements changes while a simulation runs:
//   u  exogenous inputs, held over a step (a vehicle's speed for C_r(V)); each model
//      documents its own layout (vehicle_model.hpp: VehicleInput),
//   z  auxiliary states that the integrator advances beside q and q̇ (integrators.hpp),
//      such as a controller's integral, at a rate held over each step;
//   x  first-order states of the force elements (a tyre's contact-patch deflection), which
//      the integrator advances with q and q̇ in every stage, at the rates the elements
//      write (ForceOutput::state_rates).

#include <Eigen/Core>
#include <array>
#include <cstddef>

namespace steercal::dynamics {

/// A read-only view of caller-owned doubles. Not std::span: the Simbody peer's
/// translation units, which include these headers, are C++17.
class ValueView {
 public:
  ValueView() = default;
  ValueView(const double* data, std::size_t size) : data_(data), size_(size) {}
  template <std::size_t N>
  ValueView(const std::array<double, N>& values) : data_(values.data()), size_(N) {}
  ValueView(const Eigen::VectorXd& values)
      : data_(values.data()), size_(static_cast<std::size_t>(values.size())) {}
  std::size_t size() const { return size_; }
  double operator[](std::size_t i) const { return data_[i]; }

 private:
  const double* data_ = nullptr;
  std::size_t size_ = 0;
};

struct EvaluationInputs {
  ValueView u, z, x;
};

}  // namespace steercal::dynamics

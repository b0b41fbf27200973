#include "tyres.hpp"

namespace steercal::dynamics {

void addTyres(const VehicleSpec& spec, const VehicleModel& vehicle, LongitudinalMode mode,
              VehicleForces& forces) {
  for (WheelPosition p : kWheelPositions) {
    const WheelIndices& w = vehicle.wheels[static_cast<std::size_t>(p)];
    auto tyre =
        std::make_shared<Tyre<double>>(tyreLawFor(w.front ? spec.tyres.front : spec.tyres.rear),
                                       w.body, w.spin_coordinate, w.spin_axis_in_body, mode);
    forces.tyres[static_cast<std::size_t>(p)] = tyre;
    forces.elements.push_back(tyre);
  }
}

}  // namespace steercal::dynamics

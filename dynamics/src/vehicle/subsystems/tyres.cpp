#include "tyres.hpp"

namespace steercal::dynamics {

void addTyres(const VehicleSpec& spec, const VehicleModel& vehicle, LongitudinalMode mode,
              VehicleForces& forces) {
  for (WheelPosition p : kWheelPositions) {
    const WheelIndices& w = vehicle.wheels[static_cast<std::size_t>(p)];
    // Slip mode's contact-patch deflections are the first-order states x, by WheelPosition.
    const int state = mode == LongitudinalMode::Slip ? static_cast<int>(p) : -1;
    auto tyre =
        std::make_shared<Tyre<double>>(tyreLawFor(w.front ? spec.tyres.front : spec.tyres.rear),
                                       w.body, w.spin_coordinate, w.spin_axis_in_body, mode, state);
    forces.tyres[static_cast<std::size_t>(p)] = tyre;
    forces.elements.push_back(tyre);
  }
}

}  // namespace steercal::dynamics

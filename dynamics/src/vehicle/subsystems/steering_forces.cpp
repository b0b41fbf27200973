#include "steering_forces.hpp"

#include "steercal/dynamics/vehicle/steering_column.hpp"
#include "steercal/dynamics/vehicle/stop_law.hpp"

namespace steercal::dynamics {
namespace {

/// The column's generalized forces on the steering wheel, pinion and rack coordinates, all
/// relative to the chassis, so the chassis takes every reaction.
class SteeringColumn final : public ForceElement<double> {
 public:
  SteeringColumn(const VehicleModel& vehicle, const TravelStopSpec& end_stop)
      : wheel_(vehicle.coordinate(VehicleCoordinate::SteeringWheel)),
        pinion_(vehicle.coordinate(VehicleCoordinate::Pinion)),
        rack_(vehicle.coordinate(VehicleCoordinate::Rack)),
        law_{*vehicle.column},
        end_stop_(end_stop),
        driver_(vehicle.wheel_torque) {}

  void apply(const ForceInput<double>& in, ForceOutput<double>& out) const override {
    const double torsion =
        law_.torsionBarTorque(in.q[wheel_] - in.q[pinion_], in.qd[wheel_] - in.qd[pinion_]);
    out.generalized[wheel_] += driver_(in.t, in.inputs.u) - torsion;
    out.generalized[pinion_] += law_.pinionTorque(torsion);
    const double r = in.q[rack_], rate = in.qd[rack_];
    // Each end stop pushes the rack back towards centre (stop_law.hpp).
    out.generalized[rack_] +=
        law_.rackFriction(rate) - end_stop_.force(r, rate) + end_stop_.force(-r, -rate);
  }
  double potentialEnergy(const ForceInput<double>& in) const override {
    const double r = in.q[rack_];
    return law_.energy(in.q[wheel_] - in.q[pinion_]) + end_stop_.energy(r) + end_stop_.energy(-r);
  }

 private:
  int wheel_, pinion_, rack_;
  SteeringColumnLaw law_;
  StopLaw end_stop_;
  WheelTorque driver_;
};

}  // namespace

void addSteeringForces(const VehicleSpec& spec, const VehicleModel& vehicle,
                       ForceElements<double>& elements) {
  if (vehicle.steering_mode != SteeringMode::Torque) return;
  elements.push_back(std::make_shared<SteeringColumn>(vehicle, *spec.steering.rack_end_stop));
}

}  // namespace steercal::dynamics

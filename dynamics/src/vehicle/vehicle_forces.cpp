#include "steercal/dynamics/vehicle/vehicle_forces.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "subsystems/brakes.hpp"
#include "subsystems/powertrain.hpp"
#include "subsystems/steering_forces.hpp"
#include "subsystems/suspension_forces.hpp"
#include "subsystems/tyres.hpp"

namespace steercal::dynamics {

double forwardSpeed(const VehicleModel& vehicle, const std::vector<BodyMotion<double>>& bodies) {
  const BodyMotion<double>& c = bodies[static_cast<std::size_t>(vehicle.chassis)];
  const Vec3 rho =
      c.rotation * vehicle.model.bodies()[static_cast<std::size_t>(vehicle.chassis)].com;
  return c.rotation.col(0).dot(c.velocity + c.omega.cross(rho));
}

double drivenWheelSpin(const VehicleModel& vehicle, bool front_axle, const Eigen::VectorXd& qd) {
  double sum = 0.0;
  for (const WheelIndices& w : vehicle.wheels)
    if (w.front == front_axle) sum += qd[w.spin_coordinate];
  return 0.5 * sum;
}

namespace {

class SpeedHoldDrive final : public ForceElement<double> {
 public:
  SpeedHoldDrive(const VehicleModel& vehicle, const SpeedHold& hold)
      : vehicle_(vehicle), hold_(hold) {}
  void apply(const ForceInput<double>& in, ForceOutput<double>& out) const override {
    if (in.inputs.z.size() < static_cast<std::size_t>(kSpeedHoldStateCount))
      throw std::invalid_argument("the speed hold needs its integral in the auxiliary states");
    const double force =
        hold_.force(forwardSpeed(vehicle_, in.bodies), in.inputs.z[kSpeedHoldIntegral]);
    for (int k = 0; k < 2; ++k) {
      const WheelIndices& w = vehicle_.wheels[static_cast<std::size_t>(k)];
      const BodyMotion<double>& b = in.bodies[static_cast<std::size_t>(w.body)];
      const Vec3 s = b.rotation * w.spin_axis_in_body;
      const Vec3 heading = s.cross(Vec3::UnitZ()).normalized();
      addPointForce(in.model, in.bodies, BodyPoint{w.body, Vec3::Zero()},
                    Vector3<double>(0.5 * force * heading), out.loads);
    }
  }

 private:
  const VehicleModel& vehicle_;
  SpeedHold hold_;
};

}  // namespace

VehicleForces makeVehicleForces(const VehicleSpec& spec, const VehicleModel& vehicle,
                                const SpringPreloads& preloads, const ForceOptions& options) {
  if (options.longitudinal == LongitudinalMode::Slip)
    for (const auto& [axle, tyre] :
         {std::pair{"front", &spec.tyres.front}, std::pair{"rear", &spec.tyres.rear}})
      if (!tyre->longitudinal_relaxation_length)
        throw std::invalid_argument(
            std::string("slip mode builds each tyre's longitudinal force over its relaxation "
                        "length, and the vehicle '") +
            spec.name + "' has no tyres." + axle +
            ".longitudinal_relaxation_length (docs/vehicle-file.md)");
  VehicleForces forces;
  addSuspensionForces(spec, vehicle, preloads, forces.elements);
  addSteeringForces(spec, vehicle, forces.elements);
  addTyres(spec, vehicle, options.longitudinal, forces);
  if (options.brakes) addBrakes(spec, vehicle, forces.elements);
  if (options.powertrain) {
    addPowertrain(spec, vehicle, forces.elements);
    forces.powertrain = PowertrainLaw{*spec.powertrain};
  }
  if (options.speed_hold)
    forces.elements.push_back(std::make_shared<SpeedHoldDrive>(vehicle, *options.speed_hold));
  return forces;
}

}  // namespace steercal::dynamics

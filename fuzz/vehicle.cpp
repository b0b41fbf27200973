// libFuzzer harness of the vehicle-file reader (docs/reliability.md#fuzzing). A
// VehicleFileError is the reader's one way to refuse a file; anything else that escapes, a
// sanitizer report or a hang is a bug. A vehicle it accepts must be all finite numbers
// (std::abort, with the stack naming the field, otherwise): the models trust the spec.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string_view>

#include "steercal/kinematics/vehicle_file.hpp"

namespace {

using steercal::VehicleSpec;

void requireFinite(double x) {
  if (!std::isfinite(x)) std::abort();
}
template <typename Derived>
void requireFinite(const Eigen::MatrixBase<Derived>& m) {
  if (!m.allFinite()) std::abort();
}
void requireFinite(const steercal::RigidBodySpec& b) {
  requireFinite(b.mass);
  requireFinite(b.cg);
  requireFinite(b.inertia);
}
void requireFinite(const steercal::WheelInertiaSpec& w) {
  for (double x : {w.mass, w.spin_inertia, w.transverse_inertia}) requireFinite(x);
}
void requireFinite(const steercal::TyreSpec& t) {
  for (double x : {t.unloaded_radius, t.vertical_stiffness, t.vertical_damping, t.nominal_load,
                   t.cornering_stiffness, t.friction_coefficient, t.camber_stiffness,
                   t.pneumatic_trail, t.rolling_resistance, t.longitudinal_stiffness})
    requireFinite(x);
  if (t.longitudinal_relaxation_length) requireFinite(*t.longitudinal_relaxation_length);
}
void requireFinite(const std::optional<steercal::TravelStopSpec>& stop) {
  if (!stop) return;
  requireFinite(stop->gap);
  requireFinite(stop->damping);
  for (double x : stop->compression) requireFinite(x);
  for (double x : stop->force) requireFinite(x);
}
void requireFinite(const steercal::SuspensionStopsSpec& stops) {
  requireFinite(stops.bump);
  requireFinite(stops.rebound);
}
void requireFinite(const steercal::SteeringSpec& s) {
  for (double x : {s.rack_travel, s.rack_pinion_gain, s.rack_mass, s.pinion_polar_inertia})
    requireFinite(x);
  if (s.column)
    for (double x :
         {s.column->steering_wheel_inertia, s.column->torsion_bar_stiffness,
          s.column->torsion_bar_damping, s.column->rack_friction, s.column->power_assist_gain})
      requireFinite(x);
  requireFinite(s.rack_end_stop);
}
void requireFinite(const std::optional<double>& x) {
  if (x) requireFinite(*x);
}
void requireFinite(const std::vector<double>& xs) {
  for (double x : xs) requireFinite(x);
}
void requireFinite(const steercal::PowertrainSpec& p) {
  requireFinite(p.engine.speeds);
  requireFinite(p.engine.torques);
  requireFinite(p.gearbox.ratios);
  for (double x : {p.engine.idle_speed, p.engine.limit_speed, p.engine.inertia,
                   p.engine.friction_torque, p.clutch.capacity, p.clutch.engage_speed,
                   p.clutch.engaged_speed, p.gearbox.reverse_ratio, p.gearbox.final_drive,
                   p.gearbox.efficiency, p.gearbox.shift_up_speed, p.gearbox.shift_down_speed})
    requireFinite(x);
}
void requireFinite(const steercal::Alignment& a) {
  requireFinite(a.toe);
  requireFinite(a.camber);
}

void requireFinite(const VehicleSpec& v) {
  for (const auto& c : v.front.corners) {
    for (const auto& p : c.points) requireFinite(p);
    requireFinite(c.alignment);
    requireFinite(c.tie_rod_length);
  }
  for (double x : {v.front.lca_rotation_range, v.front.spring.stiffness, v.front.damper.damping,
                   v.front.anti_roll_bar.stiffness})
    requireFinite(x);
  requireFinite(v.front.stops);
  requireFinite(v.steering);
  for (const auto& c : v.rear.corners) {
    for (const auto& p : c.points) requireFinite(p);
    requireFinite(c.alignment);
    requireFinite(c.lower_link_length);
    requireFinite(c.upper_link_length);
  }
  requireFinite(v.rear.spring.stiffness);
  requireFinite(v.rear.damper.damping);
  requireFinite(v.rear.stops);
  if (v.brakes) requireFinite(v.brakes->front_max_torque + v.brakes->rear_max_torque);
  if (v.powertrain) requireFinite(*v.powertrain);
  const steercal::MassSpec& m = v.masses;
  requireFinite(m.chassis);
  for (const auto* side : {&m.lca, &m.uca, &m.knuckle})
    for (const auto& b : *side) requireFinite(b);
  requireFinite(m.rear_axle);
  requireFinite(m.front_wheel);
  requireFinite(m.rear_wheel);
  requireFinite(v.tyres.front);
  requireFinite(v.tyres.rear);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    requireFinite(steercal::parseVehicleText(text, "fuzz.yaml"));
  } catch (const steercal::VehicleFileError&) {
  }
  return 0;
}

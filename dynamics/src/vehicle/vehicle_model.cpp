#include "steercal/dynamics/vehicle/vehicle_model.hpp"

#include <cmath>
#include <stdexcept>

#include "steercal/common/rotation.hpp"
#include "steercal/dynamics/mbs/driven_joint.hpp"
#include "steercal/kinematics/corner_geometry.hpp"

namespace steercal::dynamics {

const char* vehicleModelName(VehicleModelKind kind) {
  switch (kind) {
    case VehicleModelKind::Model1: return "1";
    case VehicleModelKind::Model2: return "2";
    case VehicleModelKind::Model3: return "3";
    case VehicleModelKind::Model4: return "4";
  }
  return "?";
}

const char* wheelPositionName(WheelPosition position) {
  switch (position) {
    case WheelPosition::FrontLeft: return "fl";
    case WheelPosition::FrontRight: return "fr";
    case WheelPosition::RearLeft: return "rl";
    case WheelPosition::RearRight: return "rr";
  }
  return "?";
}

double VehicleModel::wheelHeight(Side side, double lca_angle) const {
  const std::size_t s = sideIndex(side);
  return lca_height_amplitude[s] * std::cos(lca_angle - lca_height_phase[s]) - lca_height_offset[s];
}

Vec3 VehicleModel::designPosition(const BodyPoint& point) const {
  Vec3 position = point.point;
  for (int body = point.body; body != kGround; body = model.bodies()[static_cast<std::size_t>(body)].joint.parent)
    position += model.bodies()[static_cast<std::size_t>(body)].joint.origin;
  return position;
}

RigidBodySpec combineBodies(const std::vector<RigidBodySpec>& parts) {
  RigidBodySpec total;
  for (const RigidBodySpec& p : parts) {
    total.mass += p.mass;
    total.cg += p.mass * p.cg;
  }
  if (total.mass > 0.0) total.cg /= total.mass;
  for (const RigidBodySpec& p : parts) {
    const Vec3 d = p.cg - total.cg;
    total.inertia += p.inertia + p.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  return total;
}

Mat3 wheelInertia(const WheelInertiaSpec& wheel, const Vec3& spin_axis) {
  const Mat3 axial = spin_axis * spin_axis.transpose();
  return wheel.spin_inertia * axial + wheel.transverse_inertia * (Mat3::Identity() - axial);
}

namespace {

/// Spin axis from design toe and camber (DESIGN §2), pointing left on both sides.
Vec3 spinAxis(const Alignment& alignment, Side side) {
  const double steer = -sideSign(side) * alignment.toe, camber = alignment.camber;
  return {-std::sin(steer) * std::cos(camber), std::cos(steer) * std::cos(camber), -sideSign(side) * std::sin(camber)};
}

RigidBodySpec pointMass(double mass, const Vec3& at) { return {mass, at, Mat3::Zero()}; }

Body makeBody(std::string name, const RigidBodySpec& mass, const Vec3& frame_origin, JointType type, int parent,
              const Vec3& joint_origin, const Vec3& axis = Vec3::UnitZ()) {
  Body b;
  b.name = std::move(name);
  b.mass = mass.mass;
  b.com = mass.mass > 0.0 ? Vec3(mass.cg - frame_origin) : Vec3::Zero();
  b.inertia = mass.inertia;  // chassis axes = body axes at design
  b.joint.type = type;
  b.joint.parent = parent;
  b.joint.origin = joint_origin;
  b.joint.axis = axis;
  return b;
}

/// The UCA's share carried by the ball joint (Model 2, DESIGN §3): its CG's distance from
/// the UCA axis over the ball joint's. The rest stays on the chassis at the point that keeps
/// the first moment, with the arm's own inertia.
struct UcaSplit {
  RigidBodySpec knuckle_part, chassis_part;
};
UcaSplit splitUca(const RigidBodySpec& uca, const FrontCornerSpec& c) {
  const Vec3 pivot = c[FrontPoint::UCA_B], axis = (c[FrontPoint::UCA_F] - pivot).normalized();
  auto distance = [&](const Vec3& p) { return (p - pivot - axis.dot(p - pivot) * axis).norm(); };
  const double share = distance(uca.cg) / distance(c[FrontPoint::UCA_U]);
  UcaSplit split;
  split.knuckle_part = pointMass(share * uca.mass, c[FrontPoint::UCA_U]);
  const double rest = (1.0 - share) * uca.mass;
  split.chassis_part = {rest, rest > 0.0 ? Vec3((uca.mass * uca.cg - split.knuckle_part.mass * c[FrontPoint::UCA_U]) / rest) : uca.cg,
                        uca.inertia};
  return split;
}

/// Model 4's front wheel orientation relative to the LCA from the fitted functions (DESIGN
/// §3): the wheel frame in the chassis is Rz(δ)·Rx(−side·γ), which puts the spin axis at the
/// angles δ and γ of DESIGN §2, preceded by Rx(−φ) when the functions are in the road frame;
/// relative to the LCA it is A(−θ) times that. Inputs: the LCA angle θ (z(θ) in closed form),
/// the rack r, the chassis roll φ.
///
/// With u1 = a (the LCA axis), u2 = A(−θ)·e_x, u3 = A(−θ)Rx(−φ)·e_z and u4 the next frame's
/// e_x, the angular velocity is ω = −θ̇·u1 − φ̇·u2 + δ̇·u3 − side·γ̇·u4 (u2 only in the road
/// frame). Its Jacobian is exact from the functions' gradients, and so is the bias α = J̇·q̇,
/// whose δ̈ and γ̈ at q̈ = 0 come from the functions' Hessians.
class SteeredWheelMotion final : public DrivenMotion {
 public:
  SteeredWheelMotion(std::shared_ptr<const WheelSteeringFunctions> functions, Vec3 lca_axis,
                     double side, double amplitude, double phase, double offset)
      : functions_(std::move(functions)), axis_(lca_axis), side_(side), amplitude_(amplitude),
        phase_(phase), offset_(offset) {}
  int inputCount() const override { return 3; }

  void evaluate(const double* q, const double* qd, ValueView u,
                DrivenJointMotion& out) const override {
    if (u.size() < static_cast<std::size_t>(kVehicleInputCount))
      throw std::invalid_argument("Model 4's steering functions need the speed input (VehicleInput)");
    const bool road = functions_->frame == fit::Frame::Road;
    const double theta = q[0], rack = q[1], phi = road ? q[2] : 0.0;
    const double z = amplitude_ * std::cos(theta - phase_) - offset_;
    const double dz = -amplitude_ * std::sin(theta - phase_), ddz = -amplitude_ * std::cos(theta - phase_);
    const double speed = u[kSteeringSpeed];
    const fit::ValueGradientHessian d = functions_->delta.evaluateWithHessian(z, rack, q[2], speed);
    const fit::ValueGradientHessian g = functions_->gamma.evaluateWithHessian(z, rack, q[2], speed);
    const Mat3 r1 = axisAngleRotation(axis_, -theta);
    const Mat3 r12 = road ? Mat3(r1 * rotationX(-phi)) : r1;
    const Mat3 r123 = r12 * rotationZ(d.value);
    out.rotation = r123 * rotationX(-side_ * g.value);
    out.translation.setZero();
    const Vec3 u1 = axis_, u2 = r1.col(0), u3 = r12.col(2), u4 = r123.col(0);
    // Gradients with respect to the inputs (θ, r, φ).
    const double grad_delta[3] = {d.d_dz * dz, d.d_dr, d.d_dphi}, grad_gamma[3] = {g.d_dz * dz, g.d_dr, g.d_dphi};
    out.J_omega.resize(3, 3);
    out.J_v.setZero(3, 3);
    out.J_omega.col(0) = -u1 + grad_delta[0] * u3 - side_ * grad_gamma[0] * u4;
    out.J_omega.col(1) = grad_delta[1] * u3 - side_ * grad_gamma[1] * u4;
    out.J_omega.col(2) = grad_delta[2] * u3 - side_ * grad_gamma[2] * u4;
    if (road) out.J_omega.col(2) -= u2;
    // Bias: the rates, the frames' rotation, and δ̈, γ̈ at q̈ = 0.
    const double theta_dot = qd[0], phi_dot = road ? qd[2] : 0.0;
    const double delta_dot = grad_delta[0] * qd[0] + grad_delta[1] * qd[1] + grad_delta[2] * qd[2];
    const double gamma_dot = grad_gamma[0] * qd[0] + grad_gamma[1] * qd[1] + grad_gamma[2] * qd[2];
    const Vec3 w1 = -theta_dot * u1, w2 = w1 - phi_dot * u2, w3 = w2 + delta_dot * u3;
    const double dz_dt = dz * theta_dot;
    // d²f/dt² at q̈ = 0: the Hessian along (ż, ṙ, φ̇), plus the z(θ) curvature term f_z·z''·θ̇².
    auto secondRate = [&](const fit::ValueGradientHessian& at) {
      return at.alongTwice(dz_dt, qd[1], qd[2]) + at.d_dz * ddz * theta_dot * theta_dot;
    };
    const double delta_ddot = secondRate(d), gamma_ddot = secondRate(g);
    out.alpha_bias = -phi_dot * w1.cross(u2) + delta_ddot * u3 + delta_dot * w2.cross(u3) -
                     side_ * (gamma_ddot * u4 + gamma_dot * w3.cross(u4));
    out.accel_bias.setZero();
  }

 private:
  std::shared_ptr<const WheelSteeringFunctions> functions_;
  Vec3 axis_;
  double side_, amplitude_, phase_, offset_;
};

}  // namespace

VehicleModel buildVehicleModel(const VehicleSpec& spec, VehicleModelKind kind, RackMotion rack,
                               const std::array<std::shared_ptr<const WheelSteeringFunctions>, 2>& steering) {
  const bool model1 = kind == VehicleModelKind::Model1;
  const bool model4 = kind == VehicleModelKind::Model4;
  const bool split_spins = kind == VehicleModelKind::Model3 || model4;
  if (model4 && (!steering[0] || !steering[1]))
    throw std::invalid_argument("Model 4 needs the steering and camber functions of both front wheels");
  const MassSpec& masses = spec.masses;
  VehicleModel v;
  v.kind = kind;
  v.steering = steering;
  Model& model = v.model;

  // Masses that Models 2–4 move from the UCA (and Model 4 from the knuckle) to other bodies.
  std::array<UcaSplit, 2> uca_split;
  for (Side side : kBothSides)
    uca_split[sideIndex(side)] = splitUca(masses.uca[sideIndex(side)], spec.front.corner(side));
  std::vector<RigidBodySpec> chassis_parts{masses.chassis};
  if (!model1)
    for (const UcaSplit& s : uca_split) chassis_parts.push_back(s.chassis_part);

  v.chassis = model.addBody(makeBody("chassis", combineBodies(chassis_parts), Vec3::Zero(), JointType::Free, kGround, Vec3::Zero()));
  const int chassis = v.chassis;

  int pinion = -1;
  if (!model4) {
    // The pinion and column turn about a longitudinal axis; only their polar inertia counts.
    const Vec3 axis = Vec3::UnitX();
    Body p = makeBody("pinion", {0.0, Vec3::Zero(), Mat3::Zero()}, Vec3::Zero(), JointType::Revolute, chassis, Vec3::Zero(), axis);
    p.inertia = spec.steering.pinion_polar_inertia * axis * axis.transpose();
    pinion = model.addBody(p);
  }
  v.rack = model.addBody(makeBody("rack", pointMass(spec.steering.rack_mass, Vec3::Zero()), Vec3::Zero(),
                                  JointType::Prismatic, chassis, Vec3::Zero(), Vec3::UnitY()));
  v.rack_coordinate = model.bodies()[static_cast<std::size_t>(v.rack)].first_coordinate;

  std::array<int, 2> knuckle{-1, -1}, uca{-1, -1};
  for (Side side : kBothSides) {
    const std::size_t s = sideIndex(side);
    const FrontCornerSpec& c = spec.front.corner(side);
    const CornerGeometry g = makeCornerGeometry(spec, side);
    v.lca_height_amplitude[s] = g.lca_height_amplitude;
    v.lca_height_phase[s] = g.lca_height_phase;
    v.lca_height_offset[s] = g.lca_height_offset;
    const std::string name(sideName(side));
    const Vec3 lca_b = c[FrontPoint::LCA_B], lca_u = c[FrontPoint::LCA_U], spindle = c[FrontPoint::SPINDLE];
    const Vec3 wheel_axis = g.design_spin_axis;

    // Model 4 carries the knuckle and the ball joint's UCA share on the LCA: they swing with
    // the arm but do not steer (the wheel's centre of mass must stay on its spin axis).
    std::vector<RigidBodySpec> lca_parts{masses.lca[s]};
    if (model4) {
      lca_parts.push_back(masses.knuckle[s]);
      lca_parts.push_back(uca_split[s].knuckle_part);
    }
    v.lca[s] = model.addBody(makeBody("lca_" + name, combineBodies(lca_parts), lca_b, JointType::Revolute, chassis, lca_b,
                                      c[FrontPoint::LCA_F] - lca_b));
    v.lca_coordinate[s] = model.bodies()[static_cast<std::size_t>(v.lca[s])].first_coordinate;

    WheelIndices& wheel = v.wheels[s];
    wheel.front = true;
    wheel.side = side;
    if (model4) {
      Body w;
      w.name = "wheel_f" + name.substr(0, 1);
      w.mass = masses.front_wheel.mass;
      w.inertia = wheelInertia(masses.front_wheel, Vec3::UnitY());
      w.joint.type = JointType::Revolute;
      w.joint.parent = v.lca[s];
      w.joint.origin = spindle - lca_b;
      w.joint.axis = Vec3::UnitY();
      w.joint.driven = std::make_shared<SteeredWheelMotion>(steering[s], g.lca_axis, sideSign(side),
                                                            g.lca_height_amplitude, g.lca_height_phase, g.lca_height_offset);
      w.joint.driven_inputs = {v.lca_coordinate[s], v.rack_coordinate, 3};
      wheel.body = model.addBody(w);
      wheel.spin_axis_in_body = Vec3::UnitY();
    } else {
      if (model1)
        uca[s] = model.addBody(makeBody("uca_" + name, masses.uca[s], c[FrontPoint::UCA_B], JointType::Revolute, chassis,
                                        c[FrontPoint::UCA_B], c[FrontPoint::UCA_F] - c[FrontPoint::UCA_B]));
      std::vector<RigidBodySpec> knuckle_parts{masses.knuckle[s]};
      if (!model1) knuckle_parts.push_back(uca_split[s].knuckle_part);
      if (split_spins) knuckle_parts.push_back({masses.front_wheel.mass, spindle, wheelInertia({0.0, 0.0, masses.front_wheel.transverse_inertia}, wheel_axis)});
      knuckle[s] = model.addBody(makeBody("knuckle_" + name, combineBodies(knuckle_parts), lca_u, JointType::Spherical, v.lca[s],
                                          lca_u - lca_b));
      Body w = makeBody("wheel_f" + name.substr(0, 1), {}, spindle, JointType::Revolute, knuckle[s], spindle - lca_u, wheel_axis);
      const WheelInertiaSpec own = split_spins ? WheelInertiaSpec{0.0, masses.front_wheel.spin_inertia, 0.0} : masses.front_wheel;
      w.mass = own.mass;
      w.inertia = wheelInertia(own, wheel_axis);
      wheel.body = model.addBody(w);
      wheel.spin_axis_in_body = wheel_axis;
    }
    wheel.spin_coordinate = model.bodies()[static_cast<std::size_t>(wheel.body)].first_coordinate;
    v.attachments.front_spring_top[s] = {chassis, c[FrontPoint::SPRING_C]};
    v.attachments.front_spring_bottom[s] = {v.lca[s], c[FrontPoint::SPRING_A] - lca_b};
  }

  // Rear axle on a free joint to the chassis, located by four links.
  const Vec3 axle_centre = 0.5 * (spec.rear.corner(Side::Left)[RearPoint::SPINDLE] + spec.rear.corner(Side::Right)[RearPoint::SPINDLE]);
  std::vector<RigidBodySpec> axle_parts{masses.rear_axle};
  if (split_spins)
    for (Side side : kBothSides) {
      const Vec3 axis = spinAxis(spec.rear.corner(side).alignment, side);
      axle_parts.push_back({masses.rear_wheel.mass, spec.rear.corner(side)[RearPoint::SPINDLE],
                            wheelInertia({0.0, 0.0, masses.rear_wheel.transverse_inertia}, axis)});
    }
  v.rear_axle = model.addBody(makeBody("rear_axle", combineBodies(axle_parts), axle_centre, JointType::Free, chassis, axle_centre));
  v.rear_axle_coordinate = model.bodies()[static_cast<std::size_t>(v.rear_axle)].first_coordinate;
  for (Side side : kBothSides) {
    const std::size_t s = sideIndex(side);
    const RearCornerSpec& c = spec.rear.corner(side);
    const Vec3 axis = spinAxis(c.alignment, side), centre = c[RearPoint::SPINDLE];
    Body w = makeBody("wheel_r" + std::string(sideName(side).substr(0, 1)), {}, centre, JointType::Revolute, v.rear_axle,
                      centre - axle_centre, axis);
    const WheelInertiaSpec own = split_spins ? WheelInertiaSpec{0.0, masses.rear_wheel.spin_inertia, 0.0} : masses.rear_wheel;
    w.mass = own.mass;
    w.inertia = wheelInertia(own, axis);
    WheelIndices& wheel = v.wheels[2 + s];
    wheel.body = model.addBody(w);
    wheel.spin_coordinate = model.bodies()[static_cast<std::size_t>(wheel.body)].first_coordinate;
    wheel.spin_axis_in_body = axis;
    wheel.front = false;
    wheel.side = side;
    v.attachments.rear_spring_top[s] = {chassis, c[RearPoint::SPRING_C]};
    v.attachments.rear_spring_bottom[s] = {v.rear_axle, c[RearPoint::SPRING_A] - axle_centre};
    v.attachments.rear_damper_top[s] = {chassis, c[RearPoint::SHOCK_C]};
    v.attachments.rear_damper_bottom[s] = {v.rear_axle, c[RearPoint::SHOCK_A] - axle_centre};
  }

  // Loop closures.
  for (Side side : kBothSides) {
    if (model4) break;
    const std::size_t s = sideIndex(side);
    const FrontCornerSpec& c = spec.front.corner(side);
    const Vec3 lca_u = c[FrontPoint::LCA_U];
    Constraint upper;
    if (model1) {
      upper.type = ConstraintType::Spherical;
      upper.a = {knuckle[s], c[FrontPoint::UCA_U] - lca_u};
      upper.b = {uca[s], c[FrontPoint::UCA_U] - c[FrontPoint::UCA_B]};
    } else {
      // The UCA as a revolute–spherical composite: UCA_U on its circle about the UCA axis.
      const Vec3 pivot = c[FrontPoint::UCA_B], axis = (c[FrontPoint::UCA_F] - pivot).normalized();
      const Vec3 arm = c[FrontPoint::UCA_U] - pivot;
      upper.type = ConstraintType::RevoluteSpherical;
      upper.a = {chassis, pivot};
      upper.axis = axis;
      upper.offset = axis.dot(arm);
      upper.length = (arm - upper.offset * axis).norm();
      upper.b = {knuckle[s], c[FrontPoint::UCA_U] - lca_u};
    }
    model.addConstraint(upper);
    Constraint tie_rod;
    tie_rod.type = ConstraintType::Distance;
    tie_rod.a = {knuckle[s], c[FrontPoint::TIEROD_U] - lca_u};
    tie_rod.b = {v.rack, c[FrontPoint::TIEROD_C]};
    tie_rod.length = (c[FrontPoint::TIEROD_U] - c[FrontPoint::TIEROD_C]).norm();
    model.addConstraint(tie_rod);
  }
  for (Side side : kBothSides) {
    const RearCornerSpec& c = spec.rear.corner(side);
    for (auto [chassis_end, axle_end] : {std::pair{RearPoint::LOWER_LINK_C, RearPoint::LOWER_LINK_A},
                                         std::pair{RearPoint::UPPER_LINK_C, RearPoint::UPPER_LINK_A}}) {
      Constraint link;
      link.type = ConstraintType::Distance;
      link.a = {v.rear_axle, c[axle_end] - axle_centre};
      link.b = {chassis, c[chassis_end]};
      link.length = (c[axle_end] - c[chassis_end]).norm();
      model.addConstraint(link);
    }
  }
  if (!model4) {
    Constraint gear;  // r = c·θ_pinion
    gear.type = ConstraintType::Gear;
    gear.coordinate = v.rack_coordinate;
    gear.other = model.bodies()[static_cast<std::size_t>(pinion)].first_coordinate;
    gear.ratio = spec.steering.rack_pinion_gain;
    model.addConstraint(gear);
  }
  v.loop_equations = model.constraintEquationCount();
  Constraint driver;
  driver.type = ConstraintType::Driving;
  driver.coordinate = v.rack_coordinate;
  driver.motion = std::move(rack);
  model.addConstraint(driver);

  // Independent: the chassis's six, the two LCA angles, the axle's bounce and roll, the spins.
  for (int k = 0; k < 6; ++k) v.independent.push_back(k);
  for (int c : v.lca_coordinate) v.independent.push_back(c);
  v.independent.push_back(v.rear_axle_coordinate + 2);
  v.independent.push_back(v.rear_axle_coordinate + 3);
  for (const WheelIndices& w : v.wheels) v.independent.push_back(w.spin_coordinate);
  if (split_spins)
    for (const WheelIndices& w : v.wheels) v.decoupled.push_back(w.spin_coordinate);
  return v;
}

}  // namespace steercal::dynamics

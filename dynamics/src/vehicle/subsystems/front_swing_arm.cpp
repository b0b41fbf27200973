// Model 4's front corner: the LCA alone on its revolute, carrying the knuckle and the ball
// joint's UCA share; the wheel hangs on it at SPINDLE, spinning in a frame the fitted
// steering and camber functions turn. No loop closures. Model 4k's is the same corner whose
// wheel frame the fitted wheel-centre path also moves, so that the wheel is where the
// double wishbone puts it (docs/vehicle-models.md, Model 4k).

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "front_corner.hpp"
#include "steercal/common/rotation.hpp"
#include "steercal/dynamics/mbs/driven_joint.hpp"
#include "steercal/kinematics/corner_geometry.hpp"
#include "uca_split.hpp"

namespace steercal::dynamics {
namespace {

/// Model 4's front wheel orientation relative to the LCA from the fitted functions
/// (docs/vehicle-models.md): the wheel frame in the chassis is Rz(δ)·Rx(−side·γ), which puts the
/// spin axis at the angles δ and γ of docs/conventions.md, preceded by Rx(−φ) when the functions
/// are in the road frame; relative to the LCA it is A(−θ) times that. Inputs: the LCA angle θ (z(θ)
/// in closed form), the rack r, the chassis roll φ.
///
/// With u1 = a (the LCA axis), u2 = A(−θ)·e_x, u3 = A(−θ)Rx(−φ)·e_z and u4 the next frame's
/// e_x, the angular velocity is ω = −θ̇·u1 − φ̇·u2 + δ̇·u3 − side·γ̇·u4 (u2 only in the road
/// frame). Its Jacobian is exact from the functions' gradients, and so is the bias α = J̇·q̇,
/// whose δ̈ and γ̈ at q̈ = 0 come from the functions' Hessians.
///
/// Model 4k's wheel centre c(z, r) (chassis frame) is at B = LCA_B + A(θ)·(d + t) with d =
/// SPINDLE − LCA_B, so the translation in the LCA frame is t = A(−θ)·p − d, p = c − LCA_B.
/// With ṗ and p̈ (at q̈ = 0) from the functions' gradients and Hessians,
///   ṫ = −θ̇·a × A(−θ)p + A(−θ)ṗ,
///   ẗ = θ̇²·a × (a × A(−θ)p) − 2θ̇·a × A(−θ)ṗ + A(−θ)p̈.
class SteeredWheelMotion final : public DrivenMotion {
 public:
  /// The motion's inputs, in the order of the joint's driven inputs.
  enum Input { kLcaAngle, kRack, kRoll, kInputCount };

  /// With `moves_centre`, the wheel frame also follows the functions' wheel-centre path
  /// (Model 4k); `lca_b` and `spindle` are the design points, chassis frame.
  SteeredWheelMotion(std::shared_ptr<const WheelSteeringFunctions> functions, Vec3 lca_axis,
                     double side, double amplitude, double phase, double offset, bool moves_centre,
                     Vec3 lca_b, Vec3 spindle)
      : functions_(std::move(functions)),
        axis_(lca_axis),
        side_(side),
        amplitude_(amplitude),
        phase_(phase),
        offset_(offset),
        moves_centre_(moves_centre),
        lca_b_(lca_b),
        spindle_(spindle) {}
  int inputCount() const override { return kInputCount; }

  void evaluate(const double* q, const double* qd, ValueView u,
                DrivenJointMotion& out) const override {
    if (u.size() < static_cast<std::size_t>(kVehicleInputCount))
      throw std::invalid_argument(
          "Model 4's steering functions need the speed input (VehicleInput)");
    const bool road = functions_->frame == fit::Frame::Road;
    const double theta = q[kLcaAngle], rack = q[kRack], phi = road ? q[kRoll] : 0.0;
    const double z = amplitude_ * std::cos(theta - phase_) - offset_;
    const double dz = -amplitude_ * std::sin(theta - phase_),
                 ddz = -amplitude_ * std::cos(theta - phase_);
    const double speed = u[kSteeringSpeed];
    const fit::ValueGradientHessian d =
        functions_->delta.evaluateWithHessian(z, rack, q[kRoll], speed);
    const fit::ValueGradientHessian g =
        functions_->gamma.evaluateWithHessian(z, rack, q[kRoll], speed);
    const Mat3 r1 = axisAngleRotation(axis_, -theta);
    const Mat3 r12 = road ? Mat3(r1 * rotationX(-phi)) : r1;
    const Mat3 r123 = r12 * rotationZ(d.value);
    out.rotation = r123 * rotationX(-side_ * g.value);
    out.translation.setZero();
    const Vec3 u1 = axis_, u2 = r1.col(0), u3 = r12.col(2), u4 = r123.col(0);
    // Gradients with respect to the inputs (θ, r, φ).
    const double grad_delta[kInputCount] = {d.d_dz * dz, d.d_dr, d.d_dphi};
    const double grad_gamma[kInputCount] = {g.d_dz * dz, g.d_dr, g.d_dphi};
    out.J_omega.resize(3, kInputCount);
    out.J_v.setZero(3, kInputCount);
    out.J_omega.col(kLcaAngle) =
        -u1 + grad_delta[kLcaAngle] * u3 - side_ * grad_gamma[kLcaAngle] * u4;
    out.J_omega.col(kRack) = grad_delta[kRack] * u3 - side_ * grad_gamma[kRack] * u4;
    out.J_omega.col(kRoll) = grad_delta[kRoll] * u3 - side_ * grad_gamma[kRoll] * u4;
    if (road) out.J_omega.col(kRoll) -= u2;
    // Bias: the rates, the frames' rotation, and δ̈, γ̈ at q̈ = 0.
    const double theta_dot = qd[kLcaAngle], rack_dot = qd[kRack], roll_dot = qd[kRoll];
    const double phi_dot = road ? roll_dot : 0.0;
    const double delta_dot = grad_delta[kLcaAngle] * theta_dot + grad_delta[kRack] * rack_dot +
                             grad_delta[kRoll] * roll_dot;
    const double gamma_dot = grad_gamma[kLcaAngle] * theta_dot + grad_gamma[kRack] * rack_dot +
                             grad_gamma[kRoll] * roll_dot;
    const Vec3 w1 = -theta_dot * u1, w2 = w1 - phi_dot * u2, w3 = w2 + delta_dot * u3;
    const double dz_dt = dz * theta_dot;
    // d²f/dt² at q̈ = 0: the Hessian along (ż, ṙ, φ̇), plus the z(θ) curvature term f_z·z''·θ̇².
    auto secondRate = [&](const fit::ValueGradientHessian& at) {
      return at.alongTwice(dz_dt, rack_dot, roll_dot) + at.d_dz * ddz * theta_dot * theta_dot;
    };
    const double delta_ddot = secondRate(d), gamma_ddot = secondRate(g);
    out.alpha_bias = -phi_dot * w1.cross(u2) + delta_ddot * u3 + delta_dot * w2.cross(u3) -
                     side_ * (gamma_ddot * u4 + gamma_dot * w3.cross(u4));
    out.accel_bias.setZero();
    if (moves_centre_) {
      followPath(r1, pathAt(z, rack, speed, dz_dt, rack_dot, secondRate), dz, theta_dot, out);
    }
  }

 private:
  /// The wheel centre relative to LCA_B (p, chassis frame), its partials in z and r, and
  /// its rate and second rate at q̈ = 0.
  struct PathPoint {
    Vec3 p, p_z, p_r, p_dot, p_ddot;
  };

  template <typename SecondRate>
  PathPoint pathAt(double z, double rack, double speed, double dz_dt, double rack_dot,
                   const SecondRate& secondRate) const {
    PathPoint c;
    const auto& centre = *functions_->wheel_centre;
    for (int i = 0; i < 3; ++i) {
      const fit::ValueGradientHessian f =
          centre[static_cast<std::size_t>(i)].evaluateWithHessian(z, rack, 0.0, speed);
      c.p[i] = f.value - lca_b_[i];
      c.p_z[i] = f.d_dz;
      c.p_r[i] = f.d_dr;
      c.p_dot[i] = f.d_dz * dz_dt + f.d_dr * rack_dot;
      c.p_ddot[i] = secondRate(f);
    }
    return c;
  }

  /// The translation t = A(−θ)·p − d of the LCA-frame wheel frame, its Jacobian and its bias.
  void followPath(const Mat3& lca_inverse, const PathPoint& c, double dz, double theta_dot,
                  DrivenJointMotion& out) const {
    const Vec3 p = lca_inverse * c.p, p_dot = lca_inverse * c.p_dot;
    out.translation = p - (spindle_ - lca_b_);
    out.J_v.col(kLcaAngle) = -axis_.cross(p) + lca_inverse * c.p_z * dz;
    out.J_v.col(kRack) = lca_inverse * c.p_r;
    out.J_v.col(kRoll).setZero();
    out.accel_bias = theta_dot * theta_dot * axis_.cross(axis_.cross(p)) -
                     2.0 * theta_dot * axis_.cross(p_dot) + lca_inverse * c.p_ddot;
  }

  std::shared_ptr<const WheelSteeringFunctions> functions_;
  Vec3 axis_;
  double side_, amplitude_, phase_, offset_;
  bool moves_centre_;
  Vec3 lca_b_, spindle_;
};

void swingArmChassisParts(const VehicleSpec& spec, Side side, std::vector<RigidBodySpec>& parts) {
  parts.push_back(splitUca(spec, side).chassis_part);
}

/// The motion of one side's wheel frame on its LCA, and the coordinates it is a function of.
std::pair<std::shared_ptr<const DrivenMotion>, std::vector<int>> wheelFrameMotion(
    VehicleBuild& build, Side side, bool moves_centre) {
  const std::size_t s = sideIndex(side);
  const FrontCornerSpec& c = build.spec.front.corner(side);
  const CornerGeometry g = makeCornerGeometry(build.spec, side);
  auto motion = std::make_shared<SteeredWheelMotion>(
      build.steering[s], g.lca_axis, sideSign(side), g.lca_height_amplitude, g.lca_height_phase,
      g.lca_height_offset, moves_centre, c[FrontPoint::LCA_B], c[FrontPoint::SPINDLE]);
  const VehicleModel& v = build.vehicle;
  std::vector<int> inputs(SteeredWheelMotion::kInputCount);
  inputs[SteeredWheelMotion::kLcaAngle] = v.coordinate(lcaAngle(side));
  inputs[SteeredWheelMotion::kRack] = v.coordinate(VehicleCoordinate::Rack);
  inputs[SteeredWheelMotion::kRoll] = v.coordinate(VehicleCoordinate::ChassisRoll);
  return {std::move(motion), std::move(inputs)};
}

void swingArmBodies(VehicleBuild& build, Side side) {
  const std::size_t s = sideIndex(side);
  const FrontCornerSpec& c = build.spec.front.corner(side);
  const MassSpec& masses = build.spec.masses;
  // The knuckle and the ball joint's UCA share ride on the LCA: they swing with the arm but
  // do not steer (the wheel's centre of mass must stay on its spin axis).
  const int lca = addLca(
      build, side, {masses.lca[s], masses.knuckle[s], splitUca(build.spec, side).knuckle_part});
  auto [motion, inputs] = wheelFrameMotion(build, side, false);
  const Vec3 spindle = c[FrontPoint::SPINDLE];
  addWheel(build, frontWheel(side), masses.front_wheel, spindle, lca,
           spindle - c[FrontPoint::LCA_B], Vec3::UnitY(), std::move(motion), std::move(inputs));
}

/// Model 4k: the knuckle and the ball joint's UCA share are a wheel carrier, driven on the LCA
/// along the fitted path, and the wheel spins on it. The carrier's frame is the wheel frame
/// (at the wheel centre, steered and cambered), so at design its mass sits where the
/// vehicle file puts it: measured, riding on the LCA instead cost 1.5% RMS of Model 1's roll
/// on the reference car (docs/vehicle-models.md, Model 4k).
void kinematicSwingArmBodies(VehicleBuild& build, Side side) {
  const std::size_t s = sideIndex(side);
  const FrontCornerSpec& c = build.spec.front.corner(side);
  const MassSpec& masses = build.spec.masses;
  const int lca = addLca(build, side, {masses.lca[s]});
  auto [motion, inputs] = wheelFrameMotion(build, side, true);
  const Vec3 spindle = c[FrontPoint::SPINDLE];
  const WheelSteeringFunctions& f = *build.steering[s];
  const Mat3 design = rotationZ(f.delta.value(0.0, 0.0, 0.0)) *
                      rotationX(-sideSign(side) * f.gamma.value(0.0, 0.0, 0.0));
  Body carrier =
      makeBody("carrier_" + std::string(sideName(side)),
               combineBodies({masses.knuckle[s], splitUca(build.spec, side).knuckle_part}), spindle,
               JointType::Driven, lca, spindle - c[FrontPoint::LCA_B]);
  carrier.com = design.transpose() * carrier.com;
  carrier.inertia = design.transpose() * carrier.inertia * design;
  carrier.joint.driven = std::move(motion);
  carrier.joint.driven_inputs = std::move(inputs);
  build.knuckle[s] = build.addBody(carrier);
  addWheel(build, frontWheel(side), masses.front_wheel, spindle, build.knuckle[s], Vec3::Zero(),
           Vec3::UnitY());
}

void noLoopClosures(VehicleBuild&, Side) {}

}  // namespace

extern const FrontCornerVariant kSwingArm{"swing arm with fitted functions", swingArmChassisParts,
                                          swingArmBodies, noLoopClosures};
extern const FrontCornerVariant kKinematicSwingArm{"swing arm with fitted functions and wheel path",
                                                   swingArmChassisParts, kinematicSwingArmBodies,
                                                   noLoopClosures};

}  // namespace steercal::dynamics

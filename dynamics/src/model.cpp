#include "steercal/dynamics/mbs/model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "steercal/dynamics/mbs/driven_joint.hpp"
#include "steercal/dynamics/mbs/spline_path.hpp"

namespace steercal::dynamics {

int Constraint::equationCount() const {
  switch (type) {
    case ConstraintType::Spherical:
      return 3;
    case ConstraintType::RevoluteSpherical:
    case ConstraintType::PointOnLine:
    case ConstraintType::PointOnPath:
      return 2;
    case ConstraintType::Distance:
    case ConstraintType::Gear:
    case ConstraintType::Driving:
    case ConstraintType::PointCoordinate:
      return 1;
  }
  return 0;
}

int Model::addBody(Body body) {
  const int index = static_cast<int>(bodies_.size());
  if (body.joint.parent != kGround && (body.joint.parent < 0 || body.joint.parent >= index))
    throw std::invalid_argument("body '" + body.name + "': its parent must be added before it");
  if (!(body.mass >= 0.0))
    throw std::invalid_argument("body '" + body.name + "': mass must not be negative");
  if (body.joint.type == JointType::Revolute || body.joint.type == JointType::Prismatic) {
    const double norm = body.joint.axis.norm();
    if (!(norm > 0.0))
      throw std::invalid_argument("body '" + body.name + "': joint axis must not be zero");
    body.joint.axis /= norm;
  }
  if (body.joint.type == JointType::Driven && !body.joint.driven)
    throw std::invalid_argument("body '" + body.name + "': a driven joint needs its motion");
  if (body.joint.driven) {
    if (static_cast<int>(body.joint.driven_inputs.size()) != body.joint.driven->inputCount())
      throw std::invalid_argument("body '" + body.name + "': the driven motion takes " +
                                  std::to_string(body.joint.driven->inputCount()) + " inputs, " +
                                  std::to_string(body.joint.driven_inputs.size()) + " are named");
    for (int input : body.joint.driven_inputs)
      if (input < 0 || input >= coordinate_count_)
        throw std::invalid_argument("body '" + body.name + "': driven input " +
                                    std::to_string(input) +
                                    " is not a coordinate of an earlier joint");
  }
  body.first_coordinate = coordinate_count_;
  coordinate_count_ += jointCoordinateCount(body.joint.type);
  body.support.clear();
  if (body.joint.parent != kGround)
    body.support = bodies_[static_cast<std::size_t>(body.joint.parent)].support;
  for (int c = body.first_coordinate; c < coordinate_count_; ++c) body.support.push_back(c);
  for (int input : body.joint.driven_inputs) body.support.push_back(input);
  std::sort(body.support.begin(), body.support.end());
  body.support.erase(std::unique(body.support.begin(), body.support.end()), body.support.end());
  bodies_.push_back(std::move(body));
  return index;
}

void Model::addConstraint(Constraint constraint) {
  auto checkBody = [&](int body) {
    if (body != kGround && (body < 0 || body >= static_cast<int>(bodies_.size())))
      throw std::invalid_argument("constraint refers to body " + std::to_string(body) +
                                  ", which does not exist");
  };
  checkBody(constraint.a.body);
  checkBody(constraint.b.body);
  auto checkCoordinate = [&](int q) {
    if (q < 0 || q >= coordinate_count_)
      throw std::invalid_argument("constraint refers to coordinate " + std::to_string(q) +
                                  ", which does not exist");
  };
  if (constraint.type == ConstraintType::Gear) {
    checkCoordinate(constraint.coordinate);
    checkCoordinate(constraint.other);
  }
  if (constraint.type == ConstraintType::Driving) {
    checkCoordinate(constraint.coordinate);
    if (!constraint.motion)
      throw std::invalid_argument("a driving constraint needs its motion f(t)");
  }
  if ((constraint.type == ConstraintType::Distance ||
       constraint.type == ConstraintType::RevoluteSpherical) &&
      !(constraint.length > 0.0))
    throw std::invalid_argument("a distance or circle radius must be positive, got " +
                                fmt::format("{:g}", constraint.length));
  if (constraint.type == ConstraintType::RevoluteSpherical ||
      constraint.type == ConstraintType::PointOnLine ||
      constraint.type == ConstraintType::PointCoordinate) {
    if (!(constraint.axis.norm() > 0.0))
      throw std::invalid_argument("constraint axis must not be zero");
    constraint.axis.normalize();
  }
  if (constraint.type == ConstraintType::PointOnPath) {
    if (!constraint.path) throw std::invalid_argument("a point-on-path constraint needs its path");
    constraint.a.point = constraint.path->origin();
  }
  (constraint.assemblyOnly() ? assembly_equation_count_ : equation_count_) +=
      constraint.equationCount();
  constraints_.push_back(std::move(constraint));
}

}  // namespace steercal::dynamics

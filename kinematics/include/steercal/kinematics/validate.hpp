#pragma once
// Physical plausibility checks on a VehicleSpec that has been read and converted to SI.
// The loader runs them and reports the problems with the file's line numbers; they can
// also be run alone on a spec built in code.

#include <string>
#include <vector>

#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal {

struct ValidationProblem {
  std::string field;  // dotted path as in the file, e.g. "bodies.lca.inertia"
  std::string value;  // the offending value, formatted for people
  std::string rule;   // what was expected
};

/// Masses positive; inertias positive definite and obeying the triangle inequality; joint
/// axes neither degenerate nor collinear; tie rods and links able to reach at design; the
/// front corners assemble at design.
std::vector<ValidationProblem> validateVehicle(const VehicleSpec& spec);

}  // namespace steercal

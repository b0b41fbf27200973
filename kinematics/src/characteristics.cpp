// The characteristics' instantiations for the scalars CornerSolver::solve is compiled for.
#include "steercal/kinematics/characteristics.hpp"

namespace steercal {

template CornerCharacteristics<double> characteristics(const CornerGeometry&,
                                                       const CornerPose<double>&, double);
template CornerCharacteristics<ceres::Jet<double, 2>> characteristics(
    const CornerGeometry&, const CornerPose<ceres::Jet<double, 2>>&, double);

}  // namespace steercal

#include "uca_split.hpp"

#include "vehicle_build.hpp"

namespace steercal::dynamics {

UcaSplit splitUca(const VehicleSpec& spec, Side side) {
  const RigidBodySpec& uca = spec.masses.uca[sideIndex(side)];
  const FrontCornerSpec& c = spec.front.corner(side);
  const Vec3 pivot = c[FrontPoint::UCA_B], axis = (c[FrontPoint::UCA_F] - pivot).normalized();
  auto distance = [&](const Vec3& p) { return (p - pivot - axis.dot(p - pivot) * axis).norm(); };
  const double share = distance(uca.cg) / distance(c[FrontPoint::UCA_U]);
  UcaSplit split;
  split.knuckle_part = pointMass(share * uca.mass, c[FrontPoint::UCA_U]);
  const double rest = (1.0 - share) * uca.mass;
  split.chassis_part = {
      rest,
      rest > 0.0 ? Vec3((uca.mass * uca.cg - split.knuckle_part.mass * c[FrontPoint::UCA_U]) / rest)
                 : uca.cg,
      uca.inertia};
  return split;
}

}  // namespace steercal::dynamics

#include "steercal/kinematics/sweep.hpp"

#include <ceres/jet.h>

#include <array>
#include <charconv>
#include <cmath>
#include <ostream>
#include <stdexcept>

namespace steercal {
namespace {

using Jet2 = ceres::Jet<double, 2>;  // seeds: 0 → r, 1 → z

void appendNumber(std::string& line, double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  line.append(buffer.data(), result.ptr);
}

/// Quotes a CSV field if it contains a separator or a quote (RFC 4180).
void appendText(std::string& line, std::string_view text) {
  if (text.find_first_of(",\"\n") == std::string_view::npos) {
    line += text;
    return;
  }
  line += '"';
  for (char c : text) {
    if (c == '"') line += '"';
    line += c;
  }
  line += '"';
}

void storeJetValues(const CornerCharacteristics<Jet2>& c, SweepPoint& point) {
  CornerCharacteristics<double>& v = point.values;
  v.delta_chassis = c.delta_chassis.a;
  v.gamma_chassis = c.gamma_chassis.a;
  v.delta_road = c.delta_road.a;
  v.gamma_road = c.gamma_road.a;
  v.toe = c.toe.a;
  v.caster = c.caster.a;
  v.kingpin_inclination = c.kingpin_inclination.a;
  v.scrub_radius = c.scrub_radius.a;
  v.trail = c.trail.a;
  for (int i = 0; i < 3; ++i) v.wheel_centre[i] = c.wheel_centre[i].a;
  v.wheel_centre_travel = c.wheel_centre_travel.a;
  point.ddelta_dr = c.delta_chassis.v[0];
  point.ddelta_dz = c.delta_chassis.v[1];
  point.dgamma_dr = c.gamma_chassis.v[0];
  point.dgamma_dz = c.gamma_chassis.v[1];
  point.ddelta_road_dr = c.delta_road.v[0];
  point.ddelta_road_dz = c.delta_road.v[1];
  point.dgamma_road_dr = c.gamma_road.v[0];
  point.dgamma_road_dz = c.gamma_road.v[1];
}

/// A safety net: a value that is not finite is never written as a number.
void markIfNotFinite(SweepPoint& point) {
  for (double v : sweepPointValues(point)) {
    if (std::isfinite(v)) continue;
    point.status = PoseStatus::NewtonNotConverged;
    point.reason = "a characteristic evaluated to a non-finite value at this pose";
    return;
  }
}

}  // namespace

double SweepAxis::value(int index) const {
  if (count == 1 || index == 0) return min;
  if (index == count - 1) return max;
  // Weighted so that a symmetric axis is exactly antisymmetric, with an exact 0 in the middle.
  const double n = count - 1.0, i = index;
  const double v = (min * (n - i) + max * i) / n;
  return std::abs(v) <= 1e-12 * (max - min) ? 0.0 : v;
}

std::vector<double> SweepAxis::values() const {
  std::vector<double> v(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) v[static_cast<std::size_t>(i)] = value(i);
  return v;
}

std::size_t SweepGrid::poseCount() const {
  return static_cast<std::size_t>(rack.count) * static_cast<std::size_t>(height.count) *
         static_cast<std::size_t>(roll.count);
}

std::size_t SweepResult::index(Side side, int rack, int height, int roll) const {
  const auto nr = static_cast<std::size_t>(grid.rack.count);
  const auto nz = static_cast<std::size_t>(grid.height.count);
  const auto nphi = static_cast<std::size_t>(grid.roll.count);
  return ((sideIndex(side) * nr + static_cast<std::size_t>(rack)) * nz +
          static_cast<std::size_t>(height)) *
             nphi +
         static_cast<std::size_t>(roll);
}

std::size_t SweepResult::okCount() const {
  std::size_t n = 0;
  for (const SweepPoint& p : points) n += p.status == PoseStatus::Ok ? 1 : 0;
  return n;
}

SweepResult runSweep(const VehicleSpec& spec, const SweepGrid& grid,
                     const CornerSolverOptions& options, const SweepProgress& progress) {
  for (const SweepAxis* axis : {&grid.rack, &grid.height, &grid.roll}) {
    if (axis->count < 1 || (axis->count == 1 && axis->max != axis->min))
      throw std::invalid_argument(
          "sweep axis needs at least one value, and one value needs min = max");
  }
  SweepResult result;
  result.grid = grid;
  result.points.resize(2 * grid.poseCount());
  const std::size_t total =
      2 * static_cast<std::size_t>(grid.rack.count) * static_cast<std::size_t>(grid.height.count);
  std::size_t done = 0;
  for (Side side : kBothSides) {
    const CornerGeometry geometry = makeCornerGeometry(spec, side);
    CornerSolver solver(geometry, options);
    for (int iz = 0; iz < grid.height.count; ++iz) {
      for (int k = 0; k < grid.rack.count; ++k) {
        const int ir = iz % 2 == 0 ? k : grid.rack.count - 1 - k;  // serpentine
        const double rack = grid.rack.value(ir), height = grid.height.value(iz);
        const CornerPose<Jet2> pose = solver.solve(Jet2(rack, 0), Jet2(height, 1));
        for (int iphi = 0; iphi < grid.roll.count; ++iphi) {
          SweepPoint& point = result.points[result.index(side, ir, iz, iphi)];
          point.side = side;
          point.rack = rack;
          point.height = height;
          point.roll = grid.roll.value(iphi);
          point.status = pose.status;
          if (pose.ok()) {
            storeJetValues(characteristics(geometry, pose, point.roll), point);
            markIfNotFinite(point);
          } else {
            point.reason = pose.reason;
          }
        }
        ++done;
        if (progress) progress(done, total);
      }
    }
  }
  return result;
}

const std::array<std::string_view, kSweepValueCount>& sweepValueColumns() {
  static constexpr std::array<std::string_view, kSweepValueCount> columns = {"delta_chassis_rad",
                                                                             "gamma_chassis_rad",
                                                                             "delta_road_rad",
                                                                             "gamma_road_rad",
                                                                             "toe_rad",
                                                                             "caster_rad",
                                                                             "kpi_rad",
                                                                             "scrub_radius_m",
                                                                             "trail_m",
                                                                             "wc_x_m",
                                                                             "wc_y_m",
                                                                             "wc_z_m",
                                                                             "wc_travel_m",
                                                                             "ddelta_dr",
                                                                             "ddelta_dz",
                                                                             "dgamma_dr",
                                                                             "dgamma_dz",
                                                                             "ddelta_road_dr",
                                                                             "ddelta_road_dz",
                                                                             "dgamma_road_dr",
                                                                             "dgamma_road_dz"};
  return columns;
}

namespace {

/// The value columns' fields of a point, in column order: the one place that order lives.
template <typename Point>
auto valueFields(Point& p) {
  auto& c = p.values;
  return std::array{&c.delta_chassis,
                    &c.gamma_chassis,
                    &c.delta_road,
                    &c.gamma_road,
                    &c.toe,
                    &c.caster,
                    &c.kingpin_inclination,
                    &c.scrub_radius,
                    &c.trail,
                    &c.wheel_centre.x(),
                    &c.wheel_centre.y(),
                    &c.wheel_centre.z(),
                    &c.wheel_centre_travel,
                    &p.ddelta_dr,
                    &p.ddelta_dz,
                    &p.dgamma_dr,
                    &p.dgamma_dz,
                    &p.ddelta_road_dr,
                    &p.ddelta_road_dz,
                    &p.dgamma_road_dr,
                    &p.dgamma_road_dz};
}

}  // namespace

std::array<double, kSweepValueCount> sweepPointValues(const SweepPoint& p) {
  std::array<double, kSweepValueCount> values{};
  const auto fields = valueFields(p);
  static_assert(fields.size() == kSweepValueCount);
  for (std::size_t k = 0; k < kSweepValueCount; ++k) values[k] = *fields[k];
  return values;
}

void setSweepPointValues(SweepPoint& p, const std::array<double, kSweepValueCount>& values) {
  const auto fields = valueFields(p);
  for (std::size_t k = 0; k < kSweepValueCount; ++k) *fields[k] = values[k];
}

std::vector<std::string> sweepCsvColumns() {
  std::vector<std::string> columns = {"side", "r_m", "z_m", "phi_rad", "status"};
  for (std::string_view name : sweepValueColumns()) columns.emplace_back(name);
  columns.emplace_back("reason");
  return columns;
}

void writeSweepCsv(const SweepResult& result, std::ostream& out) {
  std::string line;
  for (const std::string& column : sweepCsvColumns()) {
    if (!line.empty()) line += ',';
    line += column;
  }
  out << line << '\n';
  for (const SweepPoint& p : result.points) {
    line.clear();
    line += sideName(p.side);
    for (double v : {p.rack, p.height, p.roll}) {
      line += ',';
      appendNumber(line, v);
    }
    line += ',';
    line += statusWord(p.status);
    for (double v : sweepPointValues(p)) {
      line += ',';
      if (p.status == PoseStatus::Ok) appendNumber(line, v);
    }
    line += ',';
    appendText(line, p.reason);
    line += '\n';
    out << line;
  }
}

}  // namespace steercal

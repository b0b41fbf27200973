#pragma once
// Grid sweeps of the Model 1 front corner over rack r × wheel height z × roll φ
// (docs/kinematics.md#sweeps), for both wheels, with exact ∂/∂r and ∂/∂z from Jets, and the CSV
// table format.
//
// The corner's kinematics do not depend on φ (it only rotates the road frame), so each
// (side, r, z) is solved once and evaluated at every φ. Poses are visited in a serpentine
// order so that every solve is warm-started from a neighbour.

#include <array>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "steercal/kinematics/characteristics.hpp"
#include "steercal/kinematics/corner_solver.hpp"
#include "steercal/kinematics/vehicle_spec.hpp"

namespace steercal {

/// `count` evenly spaced values from `min` to `max` inclusive (one value: `min`, and then
/// `max` must equal `min`). A value within rounding (1e-12 of the span) of zero is exactly 0,
/// so that the design position is on the grid when the grid passes through it.
struct SweepAxis {
  double min = 0.0;
  double max = 0.0;
  int count = 1;
  double value(int index) const;
  std::vector<double> values() const;
};

struct SweepGrid {
  SweepAxis rack;
  SweepAxis height;
  SweepAxis roll;
  std::size_t poseCount() const;  // per side
};

/// One row of the table: one (side, r, z, φ).
struct SweepPoint {
  Side side = Side::Left;
  double rack = 0.0, height = 0.0, roll = 0.0;
  PoseStatus status = PoseStatus::Ok;
  CornerCharacteristics<double> values;
  // Exact partial derivatives, rad/m.
  double ddelta_dr = 0.0, ddelta_dz = 0.0;  // chassis frame
  double dgamma_dr = 0.0, dgamma_dz = 0.0;
  double ddelta_road_dr = 0.0, ddelta_road_dz = 0.0;
  double dgamma_road_dr = 0.0, dgamma_road_dz = 0.0;
  std::string reason;  // empty when ok
};

struct SweepResult {
  SweepGrid grid;
  /// Rows in canonical order: side (left, right), then r, then z, then φ.
  std::vector<SweepPoint> points;
  std::size_t index(Side side, int rack, int height, int roll) const;
  const SweepPoint& at(Side side, int rack, int height, int roll) const {
    return points[index(side, rack, height, roll)];
  }
  std::size_t okCount() const;
};

/// Called after each solved (side, r, z) with the number done and the total.
using SweepProgress = std::function<void(std::size_t done, std::size_t total)>;

SweepResult runSweep(const VehicleSpec& spec, const SweepGrid& grid,
                     const CornerSolverOptions& options = {}, const SweepProgress& progress = {});

/// The numeric result columns (SI; derivatives in rad/m), shared by the CSV table and the
/// JSON output of `steercal corner`.
inline constexpr std::size_t kSweepValueCount = 21;
const std::array<std::string_view, kSweepValueCount>& sweepValueColumns();
std::array<double, kSweepValueCount> sweepPointValues(const SweepPoint& point);
void setSweepPointValues(SweepPoint& point, const std::array<double, kSweepValueCount>& values);

/// The column names of the CSV table, in order: side, r_m, z_m, phi_rad, status, the value
/// columns, reason.
std::vector<std::string> sweepCsvColumns();

/// Writes the table as CSV with a header row. Values are SI, written with the shortest
/// representation that reads back to the same double. Rows whose status is not ok have
/// empty value cells and a reason.
void writeSweepCsv(const SweepResult& result, std::ostream& out);

class SweepFileError : public std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Reads a table written by writeSweepCsv back into a SweepResult, grid included (it is
/// recovered from the distinct r, z and φ values, which must form the full grid). Throws
/// SweepFileError naming the file, the line, the column, the value and what was expected.
SweepResult readSweepCsv(const std::filesystem::path& path);
/// As readSweepCsv, from the table's text; `source` names it in messages.
SweepResult parseSweepCsv(const std::string& text, const std::string& source);

}  // namespace steercal

// Reads a sweep table back (sweep.hpp, docs/kinematics.md). The table does not store its grid:
// the grid is recovered from the rows' distinct r, z and φ, so that a row off the grid, a
// repeated row and a missing one each get a message naming the line and the value.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "steercal/common/csv_line.hpp"
#include "steercal/common/file_bytes.hpp"
#include "steercal/kinematics/sweep.hpp"

namespace steercal {
namespace {

/// The grid coordinates' bound, m or rad: far beyond any suspension's travel, and small enough
/// that the grid's spacing is a finite number.
constexpr double kLargestCoordinate = 1000.0;

class CsvReader {
 public:
  explicit CsvReader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(std::size_t line, const std::string& column, const std::string& value,
                         const std::string& expected) const {
    throw SweepFileError("sweep table " + file_ + ":" + std::to_string(line) + ": column '" +
                         column + "': got '" + value + "'; expected " + expected);
  }
  double number(std::size_t line, const std::string& column, const std::string& text) const {
    double value = 0.0;
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
      fail(line, column, text, "a finite number");
    return value;
  }
  double coordinate(std::size_t line, const std::string& column, const std::string& text) const {
    const double value = number(line, column, text);
    if (std::abs(value) > kLargestCoordinate)
      fail(line, column, text, fmt::format("a grid coordinate within ±{:g}", kLargestCoordinate));
    return value;
  }

 private:
  std::string file_;
};

PoseStatus statusFromWord(const std::string& word, bool& known) {
  for (int s = 0; s <= static_cast<int>(PoseStatus::BranchFlip); ++s) {
    if (statusWord(static_cast<PoseStatus>(s)) == word) {
      known = true;
      return static_cast<PoseStatus>(s);
    }
  }
  known = false;
  return PoseStatus::Ok;
}

struct Row {
  std::size_t line;
  SweepPoint point;
};

Row readRow(const CsvReader& csv, const std::vector<std::string>& header, std::size_t number,
            const std::string& line) {
  const std::vector<std::string> cells = splitCsvLine(line);
  if (cells.size() != header.size())
    csv.fail(number, "(row)", line,
             std::to_string(header.size()) + " cells, got " + std::to_string(cells.size()));
  SweepPoint p;
  if (cells[0] == "left")
    p.side = Side::Left;
  else if (cells[0] == "right")
    p.side = Side::Right;
  else
    csv.fail(number, header[0], cells[0], "'left' or 'right'");
  p.rack = csv.coordinate(number, header[1], cells[1]);
  p.height = csv.coordinate(number, header[2], cells[2]);
  p.roll = csv.coordinate(number, header[3], cells[3]);
  bool known = false;
  p.status = statusFromWord(cells[4], known);
  if (!known) csv.fail(number, header[4], cells[4], "'ok' or a status word of the corner solver");
  std::array<double, kSweepValueCount> values{};
  for (std::size_t k = 0; k < kSweepValueCount; ++k) {
    const std::string& cell = cells[5 + k];
    if (p.status != PoseStatus::Ok) {
      if (!cell.empty())
        csv.fail(number, header[5 + k], cell, "an empty cell on a row whose status is not ok");
    } else {
      values[k] = csv.number(number, header[5 + k], cell);
    }
  }
  setSweepPointValues(p, values);
  p.reason = cells.back();
  return {number, std::move(p)};
}

/// One axis of the grid and where each of its values lies on it.
struct GridAxis {
  SweepAxis axis;
  std::map<double, int> index;
};

/// The axis of one coordinate: the rows' distinct values, evenly spaced as SweepAxis makes
/// them. In a full grid every value of an axis is on as many rows as any other, so a value on
/// fewer than half as many rows as the most common one is a row off the grid (a typo), named as
/// such rather than taken for a grid line whose rows are missing.
GridAxis axisOf(const CsvReader& csv, const std::vector<Row>& rows, const std::string& column,
                double SweepPoint::*coordinate) {
  struct Use {
    std::size_t rows = 0, first_line = 0;
  };
  std::map<double, Use> uses;
  for (const Row& row : rows) {
    Use& use = uses[row.point.*coordinate];
    if (use.rows++ == 0) use.first_line = row.line;
  }
  const auto common = std::max_element(uses.begin(), uses.end(), [](const auto& a, const auto& b) {
    return a.second.rows < b.second.rows;
  });
  for (const auto& [value, use] : uses)
    if (2 * use.rows < common->second.rows)
      csv.fail(use.first_line, column, fmt::format("{}", value),
               fmt::format("a value of the table's evenly spaced grid: {} is on {} row{}, "
                           "{} on {}",
                           value, use.rows, use.rows == 1 ? "" : "s", common->first,
                           common->second.rows));
  GridAxis grid{{uses.begin()->first, uses.rbegin()->first, static_cast<int>(uses.size())}, {}};
  for (const auto& [value, use] : uses) {
    const int i = static_cast<int>(grid.index.size());
    const double expected = grid.axis.value(i);
    if (std::abs(expected - value) > 1e-12 * (1.0 + grid.axis.max - grid.axis.min))
      csv.fail(use.first_line, column, fmt::format("{}", value),
               fmt::format("an evenly spaced grid: value {} of the {} from {} to {} is {}", i + 1,
                           grid.axis.count, grid.axis.min, grid.axis.max, expected));
    grid.index.emplace(value, i);
  }
  return grid;
}

std::string gridPointText(const SweepResult& result, std::size_t index) {
  const auto nphi = static_cast<std::size_t>(result.grid.roll.count);
  const auto nz = static_cast<std::size_t>(result.grid.height.count);
  const auto nr = static_cast<std::size_t>(result.grid.rack.count);
  const auto roll = static_cast<int>(index % nphi), height = static_cast<int>(index / nphi % nz),
             rack = static_cast<int>(index / nphi / nz % nr);
  return fmt::format("{} at r_m {}, z_m {}, phi_rad {}",
                     index / nphi / nz / nr == 0 ? "left" : "right", result.grid.rack.value(rack),
                     result.grid.height.value(height), result.grid.roll.value(roll));
}

/// Puts each row at its grid point: each (side, r, z, φ) once, and none missing. The grid's
/// size is checked against the rows before anything of that size is allocated.
void placeOnGrid(const CsvReader& csv, std::vector<Row>& rows, const std::array<GridAxis, 3>& axes,
                 SweepResult& result) {
  const SweepGrid& g = result.grid;
  const double full = 2.0 * g.rack.count * g.height.count * g.roll.count;
  const auto failCount = [&](const std::string& missing) {
    csv.fail(rows.back().line, "(rows)", std::to_string(rows.size()) + " rows",
             fmt::format("{:g} rows: both sides at every grid point ({} r × {} z × {} phi){}", full,
                         g.rack.count, g.height.count, g.roll.count, missing));
  };
  if (full > 2.0 * static_cast<double>(rows.size())) failCount("");  // not a few rows missing
  std::vector<std::pair<std::size_t, std::size_t>> places;           // (grid index, row number)
  places.reserve(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const SweepPoint& p = rows[k].point;
    places.emplace_back(result.index(p.side, axes[0].index.at(p.rack), axes[1].index.at(p.height),
                                     axes[2].index.at(p.roll)),
                        k);
  }
  std::sort(places.begin(), places.end());
  for (std::size_t k = 1; k < places.size(); ++k)
    if (places[k].first == places[k - 1].first)
      csv.fail(rows[places[k].second].line, "(row)", gridPointText(result, places[k].first),
               fmt::format("each (side, r, z, phi) once; line {} has it too",
                           rows[places[k - 1].second].line));
  if (static_cast<double>(rows.size()) != full) {
    std::size_t missing = 0;
    while (missing < places.size() && places[missing].first == missing) ++missing;
    failCount("; none is for " + gridPointText(result, missing));
  }
  result.points.resize(rows.size());
  for (const auto& [index, k] : places) result.points[index] = std::move(rows[k].point);
}

}  // namespace

SweepResult readSweepCsv(const std::filesystem::path& path) {
  std::string text;
  try {
    text = readFileBytes(path);  // a directory or a device is refused with the path
  } catch (const FileReadError& e) {
    throw SweepFileError(std::string("sweep table ") + e.what());
  }
  return parseSweepCsv(text, path.string());
}

SweepResult parseSweepCsv(const std::string& text, const std::string& source) {
  const CsvReader csv(source);
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line))
    csv.fail(1, "(header)", "", "the header row of a steercal sweep table");
  const std::vector<std::string> header = splitCsvLine(line);
  const std::vector<std::string> expected = sweepCsvColumns();
  if (header != expected) {
    std::string list;
    for (const auto& c : expected) list += (list.empty() ? "" : ",") + c;
    csv.fail(1, "(header)", line, "the columns " + list);
  }
  std::vector<Row> rows;
  for (std::size_t number = 2; std::getline(in, line); ++number)
    if (!line.empty()) rows.push_back(readRow(csv, header, number, line));
  if (rows.empty()) csv.fail(2, "(rows)", "", "at least one row");

  const std::array<GridAxis, 3> axes{axisOf(csv, rows, header[1], &SweepPoint::rack),
                                     axisOf(csv, rows, header[2], &SweepPoint::height),
                                     axisOf(csv, rows, header[3], &SweepPoint::roll)};
  SweepResult result;
  result.grid = {axes[0].axis, axes[1].axis, axes[2].axis};
  placeOnGrid(csv, rows, axes, result);
  return result;
}

}  // namespace steercal

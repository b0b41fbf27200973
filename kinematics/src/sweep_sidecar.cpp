#include "steercal/kinematics/sweep_sidecar.hpp"

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "steercal/common/json_input.hpp"

namespace steercal {
namespace {

nlohmann::json axisJson(const SweepAxis& axis) {
  return {{"min", axis.min}, {"max", axis.max}, {"count", axis.count}};
}

template <typename T>
void set(T& out, const std::optional<T>& value) {
  if (value) out = *value;
}

void readAxis(JsonObject& grid, std::string_view key, SweepAxis& axis) {
  JsonObject a = grid.object(key);
  set(axis.min, a.number("min"));
  set(axis.max, a.number("max"));
  set(axis.count, a.integer("count", 1, 1 << 20));
  a.rejectUnknownKeys();
}

/// Row counts are whole numbers; a sweep's rows are far fewer than an int holds.
void readRows(JsonObject& doc, SweepSidecar& s) {
  constexpr int kMostRows = std::numeric_limits<int>::max();
  JsonObject rows = doc.object("rows");
  if (const auto total = rows.integer("total", 0, kMostRows))
    s.rows_total = static_cast<std::size_t>(*total);
  JsonObject by_status = rows.object("by_status");
  if (const InputJson* counts = rows.value("by_status"); by_status.present())
    for (const auto& [status, x] : counts->items())
      if (const auto count = by_status.integer(status, 0, kMostRows))
        s.rows_by_status[status] = static_cast<std::size_t>(*count);
  rows.rejectUnknownKeys();
}

}  // namespace

std::string sweepSidecarText(const SweepSidecar& s) {
  nlohmann::json doc;
  doc["schema"] = kSweepSidecarSchema;
  doc["tool"] = {{"name", "steercal"}, {"version", s.tool_version}};
  doc["vehicle"] = {
      {"file", s.vehicle_file}, {"sha256", s.vehicle_sha256}, {"name", s.vehicle_name}};
  doc["table"] = s.table;
  doc["table_sha256"] = s.table_sha256;
  doc["grid"] = {{"r_m", axisJson(s.grid.rack)},
                 {"z_m", axisJson(s.grid.height)},
                 {"phi_rad", axisJson(s.grid.roll)},
                 {"row_order", s.row_order}};
  doc["columns"] = s.columns;
  doc["conventions"] = s.conventions;
  doc["solver"] = {{"residual_tolerance_m", s.residual_tolerance},
                   {"travel_limits_enforced", s.travel_limits_enforced}};
  doc["rows"] = {{"total", s.rows_total}, {"by_status", s.rows_by_status}};
  return doc.dump(2) + "\n";
}

SweepSidecar parseSweepSidecar(const std::string& text, const std::string& source) {
  InputProblems problems(source);
  JsonReader reader(problems);
  JsonObject doc = reader.document<SweepSidecarError>(text, kSweepSidecarSchema,
                                                      std::string("'") + kSweepSidecarSchema + "'");
  SweepSidecar s;
  JsonObject tool = doc.object("tool");
  tool.text("name");
  set(s.tool_version, tool.text("version"));
  tool.rejectUnknownKeys();
  JsonObject vehicle = doc.object("vehicle");
  set(s.vehicle_file, vehicle.text("file"));
  set(s.vehicle_sha256, vehicle.text("sha256"));
  set(s.vehicle_name, vehicle.text("name"));
  vehicle.rejectUnknownKeys();
  set(s.table, doc.text("table"));
  set(s.table_sha256, doc.text("table_sha256"));
  JsonObject grid = doc.object("grid");
  readAxis(grid, "r_m", s.grid.rack);
  readAxis(grid, "z_m", s.grid.height);
  readAxis(grid, "phi_rad", s.grid.roll);
  set(s.row_order, grid.text("row_order"));
  grid.rejectUnknownKeys();
  set(s.columns, doc.texts("columns"));
  set(s.conventions, doc.namedTexts("conventions"));
  JsonObject solver = doc.object("solver");
  set(s.residual_tolerance, solver.number("residual_tolerance_m"));
  set(s.travel_limits_enforced, solver.boolean("travel_limits_enforced"));
  solver.rejectUnknownKeys();
  readRows(doc, s);
  doc.rejectUnknownKeys();
  problems.throwIfAny<SweepSidecarError>();
  return s;
}

}  // namespace steercal

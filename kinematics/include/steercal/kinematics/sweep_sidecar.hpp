#pragma once
// The sweep table's JSON sidecar (sweep.csv → sweep.json, schema `steercal.sweep/1`): the
// vehicle file and its digest, the table's digest and grid, and how the table was made.
// `steercal sweep` writes it and `steercal fit` reads it; both through this struct.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "steercal/common/input_error.hpp"
#include "steercal/kinematics/sweep.hpp"

namespace steercal {

inline constexpr const char* kSweepSidecarSchema = "steercal.sweep/1";

struct SweepSidecar {
  std::string tool_version;
  std::string vehicle_file, vehicle_sha256, vehicle_name;
  std::string table, table_sha256;  // the table's file name and the SHA-256 of its bytes
  SweepGrid grid;
  std::string row_order;
  std::vector<std::string> columns;
  std::map<std::string, std::string> conventions;  // what each quantity means
  double residual_tolerance = 0.0;                 // m
  bool travel_limits_enforced = true;
  std::size_t rows_total = 0;
  std::map<std::string, std::size_t> rows_by_status;
};

class SweepSidecarError : public InputFileError {
 public:
  SweepSidecarError(std::string file, std::vector<std::string> problems)
      : InputFileError("sweep sidecar", std::move(file), std::move(problems)) {}
};

/// The file's text (keys in sorted order, as nlohmann::json writes an object).
std::string sweepSidecarText(const SweepSidecar& sidecar);
/// Throws SweepSidecarError listing every problem of the file.
SweepSidecar parseSweepSidecar(const std::string& text, const std::string& source);

}  // namespace steercal

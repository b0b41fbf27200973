#pragma once
// crv.json, written by `steercal crv` and read by the pipeline's report: the fitted C_r(V)
// cubic and the per-speed values of crv.hpp. One struct for the writer and the reader.

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "steercal/calibration/crv.hpp"

namespace steercal::calibration {

struct CrvPointRecord {
  double speed_kph = 0.0, input_scale = 1.0, cr = 0.0, cubic_cr = 0.0;
  double yaw_error_uncorrected = 0.0, yaw_error_corrected = 0.0;
  double ay_error_uncorrected = 0.0, ay_error_corrected = 0.0;
  double steady_yaw_gain_error_uncorrected = 0.0;
};

struct CrvFile {
  std::array<double, 4> c{};  // c0..c3, V in m/s
  double cubic_rms_residual = 0.0, cubic_max_residual = 0.0;
  std::string tendency;
  std::vector<CrvPointRecord> points;
};

CrvFile crvFile(const CrvResult& result);

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CrvPointRecord, speed_kph, input_scale, cr, cubic_cr,
                                   yaw_error_uncorrected, yaw_error_corrected, ay_error_uncorrected,
                                   ay_error_corrected, steady_yaw_gain_error_uncorrected)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CrvFile, c, cubic_rms_residual, cubic_max_residual, tendency,
                                   points)

}  // namespace steercal::calibration

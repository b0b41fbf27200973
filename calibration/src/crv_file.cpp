#include "steercal/calibration/crv_file.hpp"

namespace steercal::calibration {

CrvFile crvFile(const CrvResult& result) {
  CrvFile file{result.c, result.cubic_rms_residual, result.cubic_max_residual, result.tendency, {}};
  for (const CrvPoint& p : result.points)
    file.points.push_back({p.speed_kph, p.input_scale, p.cr, p.cubic_cr, p.yaw_error_uncorrected,
                           p.yaw_error_corrected, p.ay_error_uncorrected, p.ay_error_corrected,
                           p.steady_yaw_gain_error_uncorrected});
  return file;
}

}  // namespace steercal::calibration

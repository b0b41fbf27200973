# Calibration of Model 4 against Model 1 (docs/calibration.md): response errors, C_r(V), NLopt tuning.
find_package(NLopt REQUIRED)
add_library(steercal_calibration
  src/comparison.cpp
  src/comparison_file.cpp
  src/crv_file.cpp
  src/tuning_file.cpp
  src/response_error.cpp
  src/steering_set.cpp
  src/crv.cpp
  src/tuning.cpp
)
target_include_directories(steercal_calibration PUBLIC include)
target_link_libraries(steercal_calibration
  PUBLIC steercal_vehicle nlohmann_json::nlohmann_json
  PRIVATE steercal_warnings Ceres::ceres NLopt::nlopt)

add_library(steercal_fit
  src/steering_function.cpp
  src/fit.cpp
  src/coefficient_file.cpp
)
target_include_directories(steercal_fit PUBLIC include)
target_link_libraries(steercal_fit
  PUBLIC steercal_kinematics
  PRIVATE steercal_warnings Ceres::ceres nlohmann_json::nlohmann_json)

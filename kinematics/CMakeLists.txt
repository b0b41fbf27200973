add_library(steercal_kinematics
  src/vehicle_file.cpp
  src/validate.cpp
  src/corner_geometry.cpp
  src/corner_solver.cpp
  src/characteristics.cpp
  src/sweep.cpp
  src/sweep_csv_reader.cpp
  src/sweep_sidecar.cpp
)
target_include_directories(steercal_kinematics PUBLIC include)
target_link_libraries(steercal_kinematics
  PUBLIC Eigen3::Eigen Ceres::ceres steercal_common
  PRIVATE steercal_warnings yaml-cpp)

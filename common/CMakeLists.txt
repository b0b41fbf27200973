find_package(Threads REQUIRED)
add_library(steercal_common
  src/atomic_file.cpp
  src/directory_lock.cpp
  src/output_cleanup.cpp
  src/file_bytes.cpp
  src/sha256.cpp
  src/cubic_spline.cpp
  src/pchip.cpp
  src/input_error.cpp
  src/csv_line.cpp
  src/yaml_input.cpp
  src/json_input.cpp
  src/worker_pool.cpp
)
target_include_directories(steercal_common PUBLIC include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(steercal_common
  PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json Threads::Threads fmt::fmt
  PRIVATE steercal_warnings OpenSSL::Crypto)

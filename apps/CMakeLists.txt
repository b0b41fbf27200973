# Everything but main() lives in a library so that tests can drive the commands.
add_library(steercal_cli
  steercal/commands.cpp
  steercal/quantity.cpp
  steercal/check.cpp
  steercal/corner.cpp
  steercal/sweep.cpp
  steercal/fit.cpp
  steercal/simulate.cpp
  steercal/simulate_options.cpp
  steercal/bench.cpp
  steercal/bench_file.cpp
  steercal/output_files.cpp
  steercal/compare.cpp
  steercal/calibration_arguments.cpp
  steercal/set_vehicle_check.cpp
  steercal/crv.cpp
  steercal/tune.cpp
  steercal/pipeline.cpp
  steercal/pipeline_state.cpp
  steercal/drive.cpp
  report/gnuplot.cpp
  report/report_files.cpp
  report/sweep_report.cpp
  report/fit_report.cpp
  report/pipeline_report.cpp
)
target_include_directories(steercal_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(steercal_cli
  PUBLIC steercal_kinematics steercal_fit steercal_vehicle steercal_calibration steercal_realtime
         steercal_simbody_peer CLI11::CLI11
  PRIVATE steercal_warnings nlohmann_json::nlohmann_json)

add_executable(steercal steercal/main.cpp)
target_link_libraries(steercal PRIVATE steercal_cli steercal_warnings)

include(GNUInstallDirs)
install(TARGETS steercal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

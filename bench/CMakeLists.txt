# Benchmarks are programs, never tests: run them by hand, see docs/performance.md.
add_library(steercal_bench_support INTERFACE)
target_include_directories(steercal_bench_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(bench_corner bench_corner.cpp)
target_link_libraries(bench_corner PRIVATE steercal_kinematics steercal_bench_support steercal_warnings)
target_compile_definitions(bench_corner PRIVATE STEERCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE steercal_fit steercal_bench_support steercal_warnings)
target_compile_definitions(bench_fit PRIVATE STEERCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

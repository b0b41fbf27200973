# Benchmarks are programs, never tests: run them by hand, see docs/performance.md.
add_library(steercal_bench_support INTERFACE)
target_include_directories(steercal_bench_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(steercal_bench_support INTERFACE steercal_kinematics)

add_executable(bench_corner bench_corner.cpp)
target_link_libraries(bench_corner PRIVATE steercal_kinematics steercal_bench_support steercal_warnings)
target_compile_definitions(bench_corner PRIVATE STEERCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_fit bench_fit.cpp)
target_link_libraries(bench_fit PRIVATE steercal_fit steercal_bench_support steercal_warnings)
target_compile_definitions(bench_fit PRIVATE STEERCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The dynamics core against its peer, Simbody (compiled without NDEBUG, as Debian's needs).
find_package(Simbody 3.7 CONFIG REQUIRED)
add_executable(bench_mbs bench_mbs.cpp)
target_link_libraries(bench_mbs PRIVATE steercal_dynamics steercal_kinematics steercal_bench_support steercal_warnings
                                        ${Simbody_LIBRARIES})
target_include_directories(bench_mbs SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_include_directories(bench_mbs PRIVATE ${PROJECT_SOURCE_DIR}/tests/dynamics)
target_compile_options(bench_mbs PRIVATE -UNDEBUG)
target_compile_definitions(bench_mbs PRIVATE STEERCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_mbs PROPERTIES CXX_STANDARD 17)  # Simbody 3.7's headers predate C++20

# Model 4k's right-hand side against Model 4's (the fits come from the tests' fixtures).
add_executable(bench_model4k bench_model4k.cpp)
target_link_libraries(bench_model4k PRIVATE steercal_vehicle steercal_fit steercal_bench_support steercal_warnings)
target_include_directories(bench_model4k PRIVATE ${PROJECT_SOURCE_DIR}/tests/kinematics
                                                 ${PROJECT_SOURCE_DIR}/tests/dynamics)
target_compile_definitions(bench_model4k PRIVATE STEERCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The real-time loop at 1 kHz: Models 1, 4 and 4k against an empty loop.
add_executable(bench_realtime bench_realtime.cpp)
target_link_libraries(bench_realtime PRIVATE steercal_realtime steercal_bench_support steercal_warnings)
target_compile_definitions(bench_realtime PRIVATE STEERCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

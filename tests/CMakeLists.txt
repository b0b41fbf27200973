include(GoogleTest)

# steercal_add_test(NAME SOURCES... [LIBS ...]): one GoogleTest executable, registered with ctest.
function(steercal_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main steercal_warnings)
  target_compile_definitions(${name} PRIVATE
    STEERCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STEERCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(common)
add_subdirectory(kinematics)
add_subdirectory(fit)
add_subdirectory(dynamics)
add_subdirectory(calibration)
add_subdirectory(apps)

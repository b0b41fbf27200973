include(GoogleTest)

# steercal_add_test(NAME SOURCES... [LIBS ...] [LONG pattern...]): one GoogleTest executable,
# registered with ctest. Its tests are listed when ctest runs (PRE_TEST), not as a step of
# the build. Tests matching a LONG pattern (GoogleTest's filter syntax) get the label `long`
# (`ctest -LE long` leaves them out) and a high COST, so ctest starts them first and the
# cores finish together. Under the sanitizers STEERCAL_SANITIZED is defined, and the long
# tests of the calibration and the pipeline run shorter settings (docs/reliability.md).
function(steercal_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS;LONG" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main steercal_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/kinematics
                                             ${CMAKE_CURRENT_SOURCE_DIR}/dynamics)
  target_compile_definitions(${name} PRIVATE
    STEERCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STEERCAL_BINARY_DIR="${PROJECT_BINARY_DIR}"
    $<$<BOOL:${STEERCAL_SANITIZE}>:STEERCAL_SANITIZED>)
  set(discovery DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)
  if(ARG_LONG)
    list(JOIN ARG_LONG ":" long)
    gtest_discover_tests(${name} ${discovery} TEST_FILTER "${long}" TEST_LIST ${name}_long
                         PROPERTIES LABELS long COST 1000)
    gtest_discover_tests(${name} ${discovery} TEST_FILTER "*-${long}")
  else()
    gtest_discover_tests(${name} ${discovery})
  endif()
endfunction()

# A few executables rather than one per source file: each link and each executable's
# headers cost build time. The tests keep their names; ctest runs each one on its own.
steercal_add_test(test_core
  common/test_atomic_file.cpp
  common/test_input_file.cpp
  common/test_pchip.cpp
  common/test_worker_pool.cpp
  kinematics/test_vehicle_file.cpp
  kinematics/test_corner_solver.cpp
  kinematics/test_characteristics.cpp
  kinematics/test_sweep.cpp
  fit/test_steering_function.cpp
  fit/test_fit.cpp
  fit/test_spline.cpp
  fit/test_coefficient_file.cpp
  LIBS steercal_fit)

# Model 1's Simbody peer is a library compiled the way Simbody needs; these tests do not
# include Simbody's headers.
steercal_add_test(test_dynamics
  dynamics/embedding_jet.cpp
  dynamics/test_mbs.cpp
  dynamics/test_mbs_elements.cpp
  dynamics/test_vehicle.cpp
  dynamics/test_model4k.cpp
  dynamics/test_steering_torque.cpp
  dynamics/test_driver_controls.cpp
  dynamics/test_closed_loop_driver.cpp
  dynamics/test_tyre_maneuver.cpp
  dynamics/test_simbody_vehicle.cpp
  LIBS steercal_vehicle steercal_simbody_peer
  LONG ModelAgreement.* StepSize.PapersStepsAreStableAndAccurate ReferenceManeuver.*
       Energy.* SpeedHold.* SimbodyVehicle.Model1AgreesOnTheReferenceManeuver
       SimbodyVehicle.EveryChannelAgreesWhenBothIntegrateTightly
       Model4k.UntunedFollowsModel1WithinOnePercentOnEveryManeuverAndCar)
# The dual-number instantiation is the build's largest translation unit; alone, it
# compiles beside the tests rather than in series with them.
set_source_files_properties(dynamics/embedding_jet.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

# The pipeline end to end; the interruption test runs the steercal program itself.
steercal_add_test(test_apps
  calibration/test_calibration.cpp
  apps/test_quantity.cpp
  apps/test_commands.cpp
  apps/test_outputs.cpp
  apps/test_pipeline.cpp
  LIBS steercal_cli nlohmann_json::nlohmann_json
  LONG TuningOnTheReferenceCar.* TuningOnTheCompactCar.* Crv.FittedCorrectionReducesModel4sYawRateErrorAt100Kph
       Pipeline.RunsEndToEndOnTheReferenceCarAndSkipsWhatIsUpToDate
       Pipeline.RunsOnASecondDifferentlyShapedCar
       Pipeline.AnInterruptedRunResumesWithoutRedoingFinishedStages
       Commands.CrvAndTuneWriteCalibratedSetsAndRefuseTheWrongForm)
add_dependencies(test_apps steercal)

# The real-time layer: the library API, packets, inputs, the loop, and `steercal drive` end to
# end on 127.0.0.1.
find_package(SDL2 REQUIRED)
steercal_add_test(test_realtime
  realtime/test_live_vehicle.cpp
  realtime/test_drive.cpp
  realtime/test_packets.cpp
  LIBS steercal_realtime steercal_cli SDL2::SDL2 nlohmann_json::nlohmann_json)
add_dependencies(test_realtime steercal)
# Replaces malloc to count every allocation, so it stays an executable of its own.
steercal_add_test(test_live_allocation realtime/test_live_allocation.cpp LIBS steercal_realtime)

steercal_share_precompiled_headers(test_core test_dynamics test_apps EXTRA <gtest/gtest.h>)

# The peer comparison with Simbody's own corner. Debian's Simbody needs its consumers
# compiled without NDEBUG, and Simbody 3.7's headers predate C++20's rewritten comparison
# operators (ambiguous ==), so this executable is C++17 without NDEBUG.
find_package(Simbody 3.7 CONFIG REQUIRED)
steercal_add_test(test_simbody_peer dynamics/test_simbody_peer.cpp
  LIBS steercal_dynamics steercal_kinematics ${Simbody_LIBRARIES}
  LONG SimbodyPeer.TrajectoriesOverOneSecondAgree)
target_include_directories(test_simbody_peer SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_compile_options(test_simbody_peer PRIVATE -UNDEBUG)
set_target_properties(test_simbody_peer PROPERTIES CXX_STANDARD 17)

# Replaces the global operator new/delete with counting malloc/free, on purpose, so it
# stays an executable of its own.
steercal_add_test(test_mbs_allocation dynamics/test_mbs_allocation.cpp
  LIBS steercal_dynamics steercal_kinematics)
target_compile_options(test_mbs_allocation PRIVATE -Wno-mismatched-new-delete)

# The data-driven bad-input suite (docs/reliability.md): runs the steercal program itself on
# each case of tests/bad_inputs/cases/*.yaml. The executable reads the manifests when ctest
# lists its tests, and ctest lists them again only when the executable changes: so it is
# relinked whenever a manifest changes (a build after editing a case takes a second).
file(GLOB bad_input_manifests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/cases/*.yaml)
add_executable(test_bad_inputs
  bad_inputs/bad_input_case.cpp
  bad_inputs/child_process.cpp
  bad_inputs/derive.cpp
  bad_inputs/fixture.cpp
  bad_inputs/message_rules.cpp
  bad_inputs/test_bad_inputs.cpp)
target_link_libraries(test_bad_inputs PRIVATE yaml-cpp nlohmann_json::nlohmann_json GTest::gtest_main
  steercal_warnings)
target_compile_definitions(test_bad_inputs PRIVATE
  STEERCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STEERCAL_BINARY_DIR="${PROJECT_BINARY_DIR}"
  STEERCAL_EXECUTABLE="$<TARGET_FILE:steercal>")
add_dependencies(test_bad_inputs steercal)
set_target_properties(test_bad_inputs PROPERTIES LINK_DEPENDS "${bad_input_manifests}")
gtest_discover_tests(test_bad_inputs DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS bad_input)

# The installed package: `cmake --install`, a consumer project built against it with
# find_package(steercal), and one second driven with it. Not under the sanitizers: the
# consumer is not instrumented, and an instrumented library needs the ASan runtime first.
if(NOT STEERCAL_SANITIZE)
  add_test(NAME consumer_project
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/consumer_check.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_BINARY_DIR}/consumer_check)
endif()

# examples/drive_client.py, the standard-library client, against `steercal drive`.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME drive_client_example
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/drive_client_check.sh $<TARGET_FILE:steercal>
                 ${PROJECT_BINARY_DIR}/drive_client_check)

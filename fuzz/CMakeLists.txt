# libFuzzer harnesses, one per input reader (docs/reliability.md#fuzzing). Only with
# STEERCAL_FUZZ, which also instruments the libraries (the top-level CMakeLists.txt).

# steercal_add_fuzzer(NAME SOURCE LIBS...): a harness linked with libFuzzer's main.
function(steercal_add_fuzzer name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} steercal_warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

steercal_add_fuzzer(fuzz_vehicle vehicle.cpp steercal_kinematics)
steercal_add_fuzzer(fuzz_maneuver maneuver.cpp steercal_vehicle)
steercal_add_fuzzer(fuzz_coefficients coefficients.cpp steercal_fit)
steercal_add_fuzzer(fuzz_sweep sweep.cpp steercal_kinematics)
steercal_add_fuzzer(fuzz_sweep_sidecar sweep_sidecar.cpp steercal_kinematics)
# The pipeline state's reader is the program's (apps/), which the fuzz build leaves out: its
# one source is compiled into the harness.
steercal_add_fuzzer(fuzz_pipeline_state pipeline_state.cpp steercal_common)
target_sources(fuzz_pipeline_state PRIVATE ${PROJECT_SOURCE_DIR}/apps/steercal/pipeline_state.cpp)
target_include_directories(fuzz_pipeline_state PRIVATE ${PROJECT_SOURCE_DIR}/apps)

# The real-time layer's two readers (realtime/), which the fuzz build leaves out with SDL2:
# their sources are compiled into the harnesses.
steercal_add_fuzzer(fuzz_input_packet input_packet.cpp steercal_common)
target_sources(fuzz_input_packet PRIVATE ${PROJECT_SOURCE_DIR}/realtime/src/packets.cpp)
target_include_directories(fuzz_input_packet PRIVATE ${PROJECT_SOURCE_DIR}/realtime/include)
steercal_add_fuzzer(fuzz_joystick_mapping joystick_mapping.cpp steercal_common)
target_sources(fuzz_joystick_mapping PRIVATE ${PROJECT_SOURCE_DIR}/realtime/src/joystick_mapping.cpp)
target_include_directories(fuzz_joystick_mapping PRIVATE ${PROJECT_SOURCE_DIR}/realtime/include)

add_custom_target(steercal_fuzzers DEPENDS fuzz_vehicle fuzz_maneuver fuzz_coefficients fuzz_sweep
                                           fuzz_sweep_sidecar fuzz_pipeline_state fuzz_input_packet
                                           fuzz_joystick_mapping)

# The real-time layer (docs/realtime.md): the library API of a live vehicle, and the loop's
# parts: packets, UDP, the inputs (a table, a steering wheel through SDL2), the clock and the
# recorder.
find_package(SDL2 REQUIRED)
find_package(Threads REQUIRED)
add_library(steercal_realtime
  src/live_vehicle.cpp
  src/packets.cpp
  src/udp_socket.cpp
  src/udp_input.cpp
  src/file_input.cpp
  src/joystick_mapping.cpp
  src/joystick_input.cpp
  src/fixed_rate_loop.cpp
  src/run_recorder.cpp
)
target_include_directories(steercal_realtime PUBLIC include)
target_link_libraries(steercal_realtime PUBLIC steercal_vehicle Threads::Threads
                      PRIVATE steercal_warnings yaml-cpp SDL2::SDL2)

# The installed library, libsteercal.so: the API of live_vehicle.hpp alone, which needs only
# the standard library. Everything it is built on is linked in and hidden (--exclude-libs),
# so a simulator links one library and sees none of our, Eigen's or Ceres's symbols.
add_library(steercal_shared SHARED src/live_vehicle.cpp)
set_target_properties(steercal_shared PROPERTIES
  OUTPUT_NAME steercal EXPORT_NAME steercal
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON UNITY_BUILD OFF)
target_compile_definitions(steercal_shared PUBLIC STEERCAL_SHARED_LIBRARY)
target_compile_features(steercal_shared PUBLIC cxx_std_20)
target_include_directories(steercal_shared PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(steercal_shared PRIVATE steercal_vehicle steercal_warnings)
target_link_options(steercal_shared PRIVATE -Wl,--exclude-libs,ALL)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS steercal_shared EXPORT steercalTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/steercal/realtime/live_vehicle.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/steercal/realtime)
install(EXPORT steercalTargets NAMESPACE steercal::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/steercal)
configure_package_config_file(steercalConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/steercalConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/steercal)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/steercalConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/steercalConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/steercalConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/steercal)

steercal_add_test(test_mbs test_mbs.cpp LIBS steercal_dynamics steercal_kinematics)
target_include_directories(test_mbs PRIVATE ${PROJECT_SOURCE_DIR}/tests/kinematics)

# The peer comparison with Simbody. Debian's Simbody needs its consumers compiled without
# NDEBUG (DESIGN §11), so this target undefines it.
find_package(Simbody 3.7 CONFIG REQUIRED)
steercal_add_test(test_simbody_peer test_simbody_peer.cpp LIBS steercal_dynamics steercal_kinematics ${Simbody_LIBRARIES})
target_include_directories(test_simbody_peer SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
target_include_directories(test_simbody_peer PRIVATE ${PROJECT_SOURCE_DIR}/tests/kinematics)
target_compile_options(test_simbody_peer PRIVATE -UNDEBUG)
# Simbody 3.7's headers predate C++20's rewritten comparison operators (ambiguous ==).
set_target_properties(test_simbody_peer PROPERTIES CXX_STANDARD 17)

steercal_add_test(test_mbs_allocation test_mbs_allocation.cpp LIBS steercal_dynamics steercal_kinematics)
target_include_directories(test_mbs_allocation PRIVATE ${PROJECT_SOURCE_DIR}/tests/kinematics)
# The test replaces the global operator new/delete with counting malloc/free, on purpose.
target_compile_options(test_mbs_allocation PRIVATE -Wno-mismatched-new-delete)

steercal_add_test(test_mbs_elements test_mbs_elements.cpp LIBS steercal_dynamics steercal_kinematics)
target_include_directories(test_mbs_elements PRIVATE ${PROJECT_SOURCE_DIR}/tests/kinematics)

steercal_add_test(test_vehicle test_vehicle.cpp LIBS steercal_vehicle)
target_include_directories(test_vehicle PRIVATE ${PROJECT_SOURCE_DIR}/tests/kinematics)

# Model 1 against its Simbody peer on the reference maneuver (DESIGN §8, Fig. 2). The peer
# library is compiled the way Simbody needs; this test does not include Simbody's headers.
steercal_add_test(test_simbody_vehicle test_simbody_vehicle.cpp LIBS steercal_simbody_peer steercal_vehicle)
target_include_directories(test_simbody_vehicle PRIVATE ${PROJECT_SOURCE_DIR}/tests/kinematics)

steercal_add_test(test_tyre_maneuver test_tyre_maneuver.cpp LIBS steercal_vehicle)
target_include_directories(test_tyre_maneuver PRIVATE ${PROJECT_SOURCE_DIR}/tests/kinematics)

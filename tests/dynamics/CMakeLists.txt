steercal_add_test(test_mbs test_mbs.cpp LIBS steercal_dynamics steercal_kinematics)
target_include_directories(test_mbs PRIVATE ${PROJECT_SOURCE_DIR}/tests/kinematics)

steercal_add_test(test_calibration test_calibration.cpp LIBS steercal_calibration)
target_include_directories(test_calibration PRIVATE ${PROJECT_SOURCE_DIR}/tests/kinematics ${PROJECT_SOURCE_DIR}/tests/dynamics)

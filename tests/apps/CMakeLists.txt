steercal_add_test(test_quantity test_quantity.cpp LIBS steercal_cli)
steercal_add_test(test_commands test_commands.cpp test_outputs.cpp LIBS steercal_cli nlohmann_json::nlohmann_json)
# The pipeline end to end; the interruption test runs the steercal program itself.
steercal_add_test(test_pipeline test_pipeline.cpp LIBS steercal_cli nlohmann_json::nlohmann_json)
add_dependencies(test_pipeline steercal)

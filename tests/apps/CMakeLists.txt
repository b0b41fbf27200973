steercal_add_test(test_quantity test_quantity.cpp LIBS steercal_cli)
steercal_add_test(test_commands test_commands.cpp LIBS steercal_cli nlohmann_json::nlohmann_json)

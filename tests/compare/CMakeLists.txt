gw_test(compare_command_test SOURCES compare_command_test.cpp DEPS gw_cli nlohmann_json::nlohmann_json)

# The SUMO baseline (`greenwave baseline`, sim_host/baseline/) on Debian's SUMO, offline.
gw_test(sumo_baseline_test SOURCES sumo_baseline_test.cpp DEPS gw_baseline gw_scenario)
gw_test(sumo_yellow_test SOURCES sumo_yellow_test.cpp DEPS gw_baseline)
gw_test(baseline_compare_test SOURCES baseline_compare_test.cpp DEPS gw_baseline nlohmann_json::nlohmann_json)
add_test(NAME sumo_baseline_cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sumo_baseline_cli_test.sh $<TARGET_FILE:greenwave>)
set_tests_properties(sumo_baseline_cli_test PROPERTIES ENVIRONMENT "GREENWAVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

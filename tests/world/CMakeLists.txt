# The World seam (built-in plant) and the SUMO plant on Debian's SUMO (offline).
gw_test(world_test SOURCES world_test.cpp DEPS gw_world gw_scenario)
gw_test(sumo_plant_test SOURCES sumo_plant_test.cpp DEPS gw_world_sumo gw_runner gw_scenario)
add_test(NAME sumo_cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sumo_cli_test.sh $<TARGET_FILE:greenwave>)
set_tests_properties(sumo_cli_test PROPERTIES ENVIRONMENT "GREENWAVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

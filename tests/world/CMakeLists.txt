# The World seam (built-in plant) and the SUMO plant on Debian's SUMO (offline).
gw_test(world_test SOURCES world_test.cpp DEPS gw_world gw_scenario)
gw_test(sumo_plant_test SOURCES sumo_plant_test.cpp DEPS gw_world_sumo gw_runner gw_scenario)
add_test(NAME sumo_cli_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sumo_cli_test.sh $<TARGET_FILE:greenwave>)
set_tests_properties(sumo_cli_test PROPERTIES ENVIRONMENT "GREENWAVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# Background traffic on the generated corridor ([traffic]), one test per kind.
foreach(kind side_streets slow_vehicle cut_in paper_cut_in refused)
  add_test(NAME sumo_traffic_${kind} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sumo_traffic_test.sh $<TARGET_FILE:greenwave> ${kind})
  set_tests_properties(sumo_traffic_${kind} PROPERTIES ENVIRONMENT "GREENWAVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
# sumo-gui's screenshot under Xvfb (skipped, exit 77, without xvfb-run).
add_test(NAME sumo_gui_screenshot_test COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sumo_gui_screenshot_test.sh $<TARGET_FILE:greenwave>)
set_tests_properties(sumo_gui_screenshot_test PROPERTIES ENVIRONMENT "GREENWAVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  SKIP_RETURN_CODE 77)

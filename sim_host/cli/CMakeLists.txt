gw_host_library(gw_cli SOURCES run_command.cpp compare_command.cpp plant_options.cpp target_command.cpp ecu_target_option.cpp DEPS gw_target gw_world_sumo gw_bus_run gw_faults gw_runner gw_results gw_scenario gw_analysis fmt::fmt)
target_compile_definitions(gw_cli PRIVATE GREENWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gw_executable(greenwave SOURCES main.cpp DEPS gw_cli gw_baseline gw_planning gw_analysis gw_profile gw_heap_guard)
# -rdynamic: the heap guard names the function of a run-phase allocation (bus_report.json).
set_target_properties(greenwave PROPERTIES ENABLE_EXPORTS ON)
target_compile_definitions(greenwave PRIVATE GREENWAVE_VERSION="${PROJECT_VERSION}")

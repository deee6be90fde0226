gw_host_library(gw_runner SOURCES baseline_run.cpp platoon_layout.cpp
  DEPS gw_plant gw_results gw_scenario)

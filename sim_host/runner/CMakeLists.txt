gw_host_library(gw_runner SOURCES baseline_run.cpp ecu_config.cpp platoon_run.cpp platoon_rounds.cpp
  DEPS gw_world gw_plant gw_results gw_scenario gw_ecu_app gw_ecu_node fmt::fmt)

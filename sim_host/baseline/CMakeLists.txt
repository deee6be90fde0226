# The conventional baseline on SUMO (SUMO's Krauss and CACC drivers on the scenario's corridor,
# energy from greenwave's model), the `greenwave baseline` command and its comparison table.
gw_host_library(gw_baseline SOURCES sumo_baseline.cpp sumo_yellow.cpp baseline_compare.cpp baseline_command.cpp
  DEPS gw_cli gw_world_sumo gw_world gw_model gw_results gw_scenario fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(gw_baseline PRIVATE GREENWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

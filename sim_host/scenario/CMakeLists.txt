gw_host_library(gw_scenario SOURCES scenario_loader.cpp toml_reader.cpp gain_presets.cpp secoc_keys.cpp traffic_loader.cpp
  DEPS gw_model PkgConfig::TOMLPP fmt::fmt)
target_compile_definitions(gw_scenario PRIVATE
  GREENWAVE_DEFAULT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/sim_host/scenarios")

# The host side of a bus run: plants, SPaT, V2V radio, lockstep master (docs/bus_protocol.md).
gw_host_library(gw_host_sim
  SOURCES v2v_relay.cpp host_frames.cpp host_channel.cpp host_result.cpp host_simulator.cpp progress_line.cpp ecu_processes.cpp
  DEPS gw_runner gw_results gw_scenario gw_can_codec gw_trace gw_hal fmt::fmt)

# sim_host/runner/bus_run.cpp: transports and process management of `greenwave run --bus`.
# Defined here (not in runner/) because it depends on gw_host_sim, which depends on gw_runner.
gw_host_library(gw_bus_run SOURCES ${PROJECT_SOURCE_DIR}/sim_host/runner/bus_run.cpp
  DEPS gw_host_sim gw_ecu_node gw_hal_factory gw_hal_posix gw_hal_ubus nlohmann_json::nlohmann_json fmt::fmt)
# greenwave run links the bus transports (gw_cli is defined in sim_host/cli, added before us).
target_link_libraries(gw_cli PUBLIC gw_bus_run)

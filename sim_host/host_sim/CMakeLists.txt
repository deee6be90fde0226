# The host side of a bus run: plants, SPaT, V2V radio, lockstep master (docs/bus_protocol.md).
gw_host_library(gw_host_sim
  SOURCES v2v_relay.cpp host_frames.cpp host_channel.cpp host_trace.cpp host_result.cpp host_failure.cpp host_simulator.cpp progress_line.cpp ecu_processes.cpp host_secoc.cpp
          frame_router.cpp plan_flow_control.cpp ecu_supervisor.cpp release_pacer.cpp
  DEPS gw_world gw_runner gw_results gw_scenario gw_can_codec gw_isotp gw_trace gw_hal gw_hal_posix gw_clock_mode gw_secoc fmt::fmt Threads::Threads)


# `greenwave run --bus`: transports, ECU processes (spawned or attached) and the host
# simulator put together (docs/bus_protocol.md).
gw_host_library(gw_bus_run SOURCES bus_run.cpp bus_report.cpp bus_transport.cpp ecu_reports.cpp run_phase_meter.cpp ubus_namespace.cpp
  DEPS gw_target gw_host_sim gw_ecu_main gw_runner gw_ecu_node gw_clock_mode gw_hal_factory gw_hal_posix gw_hal_ubus nlohmann_json::nlohmann_json fmt::fmt)

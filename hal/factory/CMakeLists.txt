# The bus URI grammar (no I/O), shared by the factory, the ubus backend and the CLI.
gw_host_library(gw_bus_uri SOURCES bus_uri.cpp DEPS gw_hal_slcan)
gw_host_library(gw_hal_factory SOURCES can_port_factory.cpp DEPS gw_bus_uri gw_hal_socketcan gw_hal_ubus gw_hal_inproc gw_hal_slcan_host)

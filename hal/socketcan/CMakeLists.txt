gw_host_library(gw_hal_socketcan SOURCES socketcan_convert.cpp socketcan_port.cpp DEPS gw_hal)

gw_host_library(gw_hal_posix SOURCES posix_clock.cpp DEPS gw_hal)

# The clock mode of a run and the ECU clock it makes (the one place the mode is chosen).
gw_host_library(gw_clock_mode SOURCES clock_mode.cpp DEPS gw_hal_lockstep gw_hal_posix gw_scheduler)

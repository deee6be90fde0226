# Task table and execution-time measurement of the ECU (firmware rules).
gw_firmware_library(gw_scheduler SOURCES scheduler.cpp DEPS gw_hal)

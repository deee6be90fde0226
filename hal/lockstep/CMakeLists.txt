# Lockstep time behind the HAL: the SimSync frame is the release (firmware rules: it is part of
# the ECU image).
gw_firmware_library(gw_hal_lockstep SOURCES lockstep_clock.cpp DEPS gw_hal gw_dbc)

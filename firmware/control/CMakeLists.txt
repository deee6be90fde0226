# PID-CACC (paper §3.2, after Ploeg et al. 2011), the gap guard below every command, the check
# that the radar target is the V2V partner, and the leader's trajectory tracker.
# Pure control laws, no I/O: the 10 ms control task calls them, tests call them directly.
gw_firmware_library(gw_control SOURCES cacc_controller.cpp gap_guard.cpp radar_partner.cpp trajectory_tracker.cpp DEPS gw_model)

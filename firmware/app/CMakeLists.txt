# The ECU application: strategy + control, no I/O (the scheduler and HAL wrap it).
gw_firmware_library(gw_ecu_app SOURCES ecu_app.cpp ecu_app_guards.cpp ecu_app_platoon.cpp DEPS gw_strategy gw_control gw_planner gw_traj_cache gw_model)

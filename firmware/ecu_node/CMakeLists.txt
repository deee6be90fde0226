# The ECU node: EcuApp + task table + frame codecs + ISO-TP plan transfer (firmware rules).
gw_firmware_library(gw_ecu_node SOURCES calibration_image.cpp ecu_node.cpp ecu_node_io.cpp ecu_node_platoon.cpp plan_transfer.cpp spat_input.cpp ecu_node_secoc.cpp
  DEPS gw_ecu_app gw_model gw_scheduler gw_can_codec gw_isotp gw_traj_cache gw_hal gw_secoc)

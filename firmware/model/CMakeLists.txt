# Vehicle, energy and signal models (paper §2). Firmware-safe: shared by the ECU image (DP
# cost) and the host plant, so both account energy identically.
gw_firmware_library(gw_model SOURCES
  motor_loss_model.cpp motor_map.cpp energy_model.cpp signal_timing.cpp)

# E2E protection (CRC-8 SAE J1850, alive counter, data ID; AUTOSAR E2E profile 1 style).
gw_firmware_library(gw_e2e SOURCES e2e_profile.cpp e2e_receiver.cpp)

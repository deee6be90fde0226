# Receive gate for CAN frames: ID, format, DLC, E2E and range checks with counted drops.
gw_firmware_library(gw_can_codec SOURCES frame_decoder.cpp frame_encoder.cpp DEPS gw_dbc gw_e2e)

# gw_hal: the header-only interfaces firmware may include (can_frame, can_port, clock).
# Backends live in subdirectories, one host library each.
gw_firmware_library(gw_hal)
gw_add_subdirectories()

# gw_hal: the header-only interfaces firmware may include (can_frame, can_port, clock).
# Backends live in subdirectories, one host library each.
gw_firmware_library(gw_hal)
if(CMAKE_CROSSCOMPILING)
  # The target image: the firmware-rules backends and the board; the host backends need an OS.
  add_subdirectory(lockstep)
  add_subdirectory(slcan)
  add_subdirectory(board)
else()
  gw_add_subdirectories()
endif()

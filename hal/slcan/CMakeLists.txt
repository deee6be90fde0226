# SLCAN (Lawicel serial-line CAN): the codec and the port are firmware (they run on the MCU
# over its UART); the POSIX byte stream and the slcan: URI's host port are host code.
gw_firmware_library(gw_hal_slcan SOURCES slcan_codec.cpp slcan_port.cpp DEPS gw_hal)
if(NOT CMAKE_CROSSCOMPILING)
  gw_host_library(gw_hal_slcan_host SOURCES posix_byte_stream.cpp slcan_host_port.cpp DEPS gw_hal_slcan)
endif()

# ISO 15765-2 transport in fixed buffers (firmware rules: no heap, no exceptions).
gw_firmware_library(gw_isotp SOURCES isotp_sender.cpp isotp_receiver.cpp DEPS gw_hal)

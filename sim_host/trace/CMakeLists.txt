# candump logs, pcap (LINKTYPE_CAN_SOCKETCAN) and bus-load statistics.
gw_host_library(gw_trace SOURCES candump_format.cpp candump_writer.cpp candump_reader.cpp pcap_writer.cpp bus_load.cpp
                DEPS gw_hal)

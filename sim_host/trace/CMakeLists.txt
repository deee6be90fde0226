# candump logs (every text form, plain or gzip), pcap and pcapng (LINKTYPE_CAN_SOCKETCAN) and bus load.
find_package(ZLIB REQUIRED)
gw_host_library(gw_trace SOURCES candump_format.cpp candump_writer.cpp candump_reader.cpp pcap_writer.cpp pcapng_writer.cpp bus_load.cpp
                trace_line.cpp line_source.cpp trace_clock.cpp
                DEPS gw_hal ZLIB::ZLIB)

# Worst-case bus load of a vehicle channel from the generated DBC table.
gw_host_library(gw_busload SOURCES busload.cpp DEPS gw_dbc fmt::fmt)
gw_executable(greenwave-busload SOURCES busload_main.cpp DEPS gw_busload)

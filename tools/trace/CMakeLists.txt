gw_executable(greenwave-trace SOURCES main.cpp DEPS gw_trace)

gw_executable(greenwave-trace SOURCES main.cpp decode_command.cpp bus_commands.cpp
  DEPS gw_trace gw_dbc gw_hal_factory)

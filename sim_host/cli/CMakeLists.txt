gw_host_library(gw_cli SOURCES run_command.cpp DEPS gw_runner gw_results gw_scenario fmt::fmt)
gw_executable(greenwave SOURCES main.cpp DEPS gw_cli gw_planning gw_analysis)

# greenwave-ecu: one ECU process (firmware EcuNode + HAL backends + calibration from a scenario).
# Boost.Context (Debian libboost-context-dev): the task stacks' context switch (task_stacks.hpp).
find_package(Boost 1.74 REQUIRED COMPONENTS context CONFIG)
gw_host_library(gw_ecu_main SOURCES ecu_args.cpp ecu_loop.cpp ecu_stats_json.cpp task_stacks.cpp traced_port.cpp
  DEPS gw_ecu_node gw_trace gw_hal gw_clock_mode fmt::fmt nlohmann_json::nlohmann_json Boost::context)
gw_executable(greenwave-ecu SOURCES main.cpp
  DEPS gw_ecu_main gw_runner gw_scenario gw_hal_factory gw_hal_posix gw_trace gw_heap_guard fmt::fmt)
# -rdynamic: the heap guard names the first allocation after init by function.
set_target_properties(greenwave-ecu PROPERTIES ENABLE_EXPORTS ON)
if(GREENWAVE_SANITIZE)
  target_compile_definitions(gw_ecu_main PRIVATE GW_TASK_STACKS_SANITIZED)
endif()

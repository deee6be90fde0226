# Profiling of the ECU image: heap after init, stacks, instruction counts.
gw_test(gw_ecu_heap_test SOURCES ecu_heap_test.cpp
  DEPS gw_heap_guard gw_ecu_node gw_runner gw_scenario gw_hal_inproc gw_hal_posix)
set_target_properties(gw_ecu_heap_test PROPERTIES ENABLE_EXPORTS ON)

gw_test(gw_task_stacks_test SOURCES task_stacks_test.cpp
  DEPS gw_ecu_main gw_ecu_node gw_runner gw_scenario gw_hal_inproc gw_hal_posix)

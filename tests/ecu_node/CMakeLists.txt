# EcuNode against a test host on inproc channels (the test plays the host simulator).
gw_test(gw_ecu_node_test SOURCES ecu_node_test.cpp ecu_node_plan_test.cpp ecu_node_realtime_test.cpp sync_client_test.cpp
  DEPS gw_ecu_node gw_runner gw_scenario gw_hal_inproc gw_hal_posix gw_hal_lockstep)

# greenwave-ecu exit codes and messages (bad arguments → 2, silent host → 3).
add_test(NAME ecu_node.greenwave_ecu_args
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/ecu_args_test.py
          $<TARGET_FILE:greenwave-ecu> ${CMAKE_CURRENT_SOURCE_DIR}/short_route.toml)

# greenwave-ecu as a process on the user-space bus, the test as its host.
gw_test(gw_ecu_process_test SOURCES ecu_process_test.cpp DEPS gw_can_codec gw_hal_ubus gw_hal_inproc gw_hal_lockstep)
target_compile_definitions(gw_ecu_process_test PRIVATE GREENWAVE_ECU_EXE="$<TARGET_FILE:greenwave-ecu>")
add_dependencies(gw_ecu_process_test greenwave-ecu)

# Per-task execution times on a real scenario (figures printed, not a test).
gw_executable(gw_ecu_node_profile SOURCES ecu_node_profile.cpp
  DEPS gw_ecu_node gw_runner gw_scenario gw_hal_inproc gw_hal_posix gw_hal_lockstep)

# The size comments of the ECU image (EcuApp, EcuNode) against sizeof.
gw_test(gw_memory_claims_test SOURCES memory_claims_test.cpp DEPS gw_ecu_node)

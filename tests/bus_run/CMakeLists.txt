# Bus-run tests: ubus processes vs inproc, trace determinism, attach (HIL), faults.
gw_test(bus_run_test SOURCES bus_run_test.cpp DEPS gw_trace fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(bus_run_test PRIVATE GW_GREENWAVE="$<TARGET_FILE:greenwave>"
  GW_ECU_BINARY="$<TARGET_FILE:greenwave-ecu>" GW_SHORT_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/short.toml")
add_dependencies(bus_run_test greenwave greenwave-ecu)
gw_test(platoon_bus_test SOURCES platoon_bus_test.cpp DEPS fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(platoon_bus_test PRIVATE GW_GREENWAVE="$<TARGET_FILE:greenwave>"
  GW_ECU_BINARY="$<TARGET_FILE:greenwave-ecu>"
  GW_PLATOON_SCENARIO="${PROJECT_SOURCE_DIR}/tests/strategy/platoon_short.toml")
add_dependencies(platoon_bus_test greenwave greenwave-ecu)
# The plan hops over CAN FD ([bus] plan_transfer, docs/canfd.md).
gw_test(canfd_bus_test SOURCES canfd_bus_test.cpp DEPS fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(canfd_bus_test PRIVATE GW_GREENWAVE="$<TARGET_FILE:greenwave>"
  GW_ECU_BINARY="$<TARGET_FILE:greenwave-ecu>" GW_SHORT_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/short.toml")
add_dependencies(canfd_bus_test greenwave greenwave-ecu)

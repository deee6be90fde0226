# Bus-run tests (issue 6): ubus processes vs inproc, trace determinism, faults.
# The ECU processes are greenwave-ecu when it is built, else the minimal loop gw_fake_ecu.
gw_executable(gw_fake_ecu SOURCES fake_ecu_main.cpp DEPS gw_ecu_node gw_runner gw_scenario gw_hal_factory gw_hal_posix)
if(TARGET greenwave-ecu)
  set(GW_BUS_TEST_ECU greenwave-ecu)
else()
  set(GW_BUS_TEST_ECU gw_fake_ecu)
endif()
gw_test(bus_run_test SOURCES bus_run_test.cpp DEPS gw_trace fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(bus_run_test PRIVATE GW_GREENWAVE="$<TARGET_FILE:greenwave>"
  GW_ECU_BINARY="$<TARGET_FILE:${GW_BUS_TEST_ECU}>" GW_SHORT_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/short.toml")
add_dependencies(bus_run_test greenwave ${GW_BUS_TEST_ECU})

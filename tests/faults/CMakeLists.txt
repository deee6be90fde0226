# Fault spec and injector (unit), and faulted bus runs end to end through greenwave.
gw_test(fault_injector_test SOURCES fault_injector_test.cpp DEPS gw_faults gw_world gw_can_codec)
gw_test(faults_run_test SOURCES faults_run_test.cpp DEPS fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(faults_run_test PRIVATE GW_GREENWAVE="$<TARGET_FILE:greenwave>"
  GW_SHORT_SCENARIO="${PROJECT_SOURCE_DIR}/tests/bus_run/short.toml")
add_dependencies(faults_run_test greenwave)
# SPaT phase change mid-run (inproc and ubus, lockstep) and ECU process faults (ubus, real time).
foreach(t spat_change_test ecu_process_faults_test)
  gw_test(${t} SOURCES ${t}.cpp DEPS fmt::fmt nlohmann_json::nlohmann_json)
  target_compile_definitions(${t} PRIVATE GW_GREENWAVE="$<TARGET_FILE:greenwave>"
    GW_SHORT_SCENARIO="${PROJECT_SOURCE_DIR}/tests/bus_run/short.toml")
  add_dependencies(${t} greenwave greenwave-ecu)
endforeach()

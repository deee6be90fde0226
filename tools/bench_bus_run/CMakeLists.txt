# Throughput of the lockstep bus run (docs/throughput.md): ubus and inproc, traces on and off,
# this build beside a baseline build (--old-dir), same-results check, scaling with the number
# of vehicles, the machine's wake-up floor. A plain executable that prints figures; not a CTest test.
gw_executable(bench_bus_run SOURCES bench_bus_run.cpp wake_floor.cpp DEPS fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(bench_bus_run PRIVATE GREENWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_bus_run greenwave greenwave-ecu)

# Real-time factor of the lockstep bus run (ubus, 20 ECU processes on paper-II) beside the
# in-process run. A plain executable that prints figures; not a CTest test.
gw_executable(bench_bus_run SOURCES bench_bus_run.cpp DEPS fmt::fmt nlohmann_json::nlohmann_json)
add_dependencies(bench_bus_run greenwave greenwave-ecu)

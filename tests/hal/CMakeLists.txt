gw_test(hal_frame_rules_test SOURCES frame_rules_test.cpp DEPS gw_hal)
gw_test(hal_bus_semantics_test SOURCES bus_semantics_test.cpp DEPS gw_hal_factory fmt::fmt)
gw_test(hal_socketcan_test SOURCES socketcan_test.cpp DEPS gw_hal_factory fmt::fmt)
gw_test(hal_clock_test SOURCES clock_test.cpp DEPS gw_hal_posix gw_hal_lockstep gw_hal_inproc)

gw_executable(hal_ubus_node_helper SOURCES ubus_node_helper.cpp DEPS gw_hal_ubus)
gw_test(hal_ubus_multiprocess_test SOURCES ubus_multiprocess_test.cpp DEPS gw_hal_ubus)
target_compile_definitions(hal_ubus_multiprocess_test PRIVATE GW_UBUS_HELPER="$<TARGET_FILE:hal_ubus_node_helper>")
add_dependencies(hal_ubus_multiprocess_test hal_ubus_node_helper)

gw_benchmark(hal_ubus_lockstep_bench SOURCES ubus_lockstep_bench.cpp DEPS gw_hal_ubus)
gw_test(hal_wakeup_filter_test SOURCES wakeup_filter_test.cpp DEPS gw_hal_factory gw_hal_ubus fmt::fmt)
gw_test(hal_ubus_safety_test SOURCES ubus_safety_test.cpp DEPS gw_hal_ubus)
gw_test(hal_ubus_open_race_test SOURCES ubus_open_race_test.cpp DEPS gw_hal_ubus)
gw_test(hal_ubus_ports_opened_test SOURCES ubus_ports_opened_test.cpp DEPS gw_hal_ubus)
gw_test(hal_wake_group_test SOURCES wake_group_test.cpp DEPS gw_hal_factory gw_hal_ubus fmt::fmt)
# SLCAN: the codec and the port against an in-memory stream, the host stream on a pty and a
# UNIX socket, and the slcan: URI.
gw_test(hal_slcan_codec_test SOURCES slcan_codec_test.cpp DEPS gw_hal_slcan)
gw_test(hal_slcan_port_test SOURCES slcan_port_test.cpp DEPS gw_hal_slcan)
gw_test(hal_slcan_host_test SOURCES slcan_host_test.cpp DEPS gw_hal_factory gw_hal_slcan_host)

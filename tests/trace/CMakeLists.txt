gw_test(trace_test SOURCES candump_format_test.cpp trace_io_test.cpp trace_line_test.cpp plot_columns_test.cpp
        ${PROJECT_SOURCE_DIR}/tools/trace/signal_decode.cpp ${PROJECT_SOURCE_DIR}/tools/trace/plot_command.cpp
        ${PROJECT_SOURCE_DIR}/tools/trace/decode_command.cpp ${PROJECT_SOURCE_DIR}/tools/trace/filter_check.cpp
        DEPS gw_trace gw_dbc)
target_compile_definitions(trace_test PRIVATE GW_SYSTEM_PYTHON="${GREENWAVE_SYSTEM_PYTHON}"
  GW_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/trace/plot_signals.py")
gw_test(trace_cli_test SOURCES trace_cli_test.cpp trace_cli_errors_test.cpp trace_cli_export_test.cpp)
target_compile_definitions(trace_cli_test PRIVATE GW_TRACE_CLI="$<TARGET_FILE:greenwave-trace>"
  GW_SYSTEM_PYTHON="${GREENWAVE_SYSTEM_PYTHON}" GW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(trace_cli_test greenwave-trace)

# greenwave-trace on a real (short) bus log against canmatrix, log2asc and tshark.
add_test(NAME trace_tools_test
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/trace_tools_test.py $<TARGET_FILE:greenwave>
          $<TARGET_FILE:greenwave-trace> ${GW_WIRESHARK_LUA} ${GW_DBC_FILE}
          ${PROJECT_SOURCE_DIR}/tests/bus_run/short.toml ${CMAKE_CURRENT_BINARY_DIR}/trace_tools_work)
set_tests_properties(trace_tools_test PROPERTIES TIMEOUT 300)

# CAN FD frames through replay, record and the pcap export (ubus, tshark).
add_test(NAME trace.fd_record_replay
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fd_record_replay_test.py $<TARGET_FILE:greenwave-trace>
          ${CMAKE_CURRENT_BINARY_DIR}/fd_record_replay_work)
set_tests_properties(trace.fd_record_replay PROPERTIES TIMEOUT 120)

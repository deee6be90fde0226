gw_test(trace_test SOURCES candump_format_test.cpp trace_io_test.cpp trace_line_test.cpp
        ${PROJECT_SOURCE_DIR}/tools/trace/signal_decode.cpp DEPS gw_trace gw_dbc)
target_compile_definitions(trace_test PRIVATE GW_SYSTEM_PYTHON="${GREENWAVE_SYSTEM_PYTHON}")
gw_test(trace_cli_test SOURCES trace_cli_test.cpp)
target_compile_definitions(trace_cli_test PRIVATE GW_TRACE_CLI="$<TARGET_FILE:greenwave-trace>"
  GW_SYSTEM_PYTHON="${GREENWAVE_SYSTEM_PYTHON}" GW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(trace_cli_test greenwave-trace)

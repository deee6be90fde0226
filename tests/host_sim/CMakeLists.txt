gw_test(host_sim_test SOURCES v2v_relay_test.cpp host_frames_test.cpp host_result_test.cpp tick_barrier_test.cpp host_trace_test.cpp
  frame_router_test.cpp release_pacer_test.cpp ecu_supervisor_test.cpp command_watchdog_test.cpp command_latency_test.cpp
  DEPS gw_host_sim)
# No host allocation in the run phase of a bus run (bus_report.json run_phase, counted by the
# heap guard linked into greenwave), per transport and V2V configuration.
foreach(c inproc inproc_v2v inproc_no_traces ubus inproc_progress inproc_faults)
  add_test(NAME host_sim.run_phase_heap.${c}
    COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/host_heap_test.py --greenwave $<TARGET_FILE:greenwave>
            --ecu-binary $<TARGET_FILE:greenwave-ecu> --scenario ${PROJECT_SOURCE_DIR}/tests/bus_run/short.toml --case ${c})
  set_tests_properties(host_sim.run_phase_heap.${c} PROPERTIES TIMEOUT 600)
endforeach()

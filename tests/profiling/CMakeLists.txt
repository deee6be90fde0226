# Profiling of the ECU image: heap after init, stacks, instruction counts.
gw_test(gw_ecu_heap_test SOURCES ecu_heap_test.cpp
  DEPS gw_heap_guard gw_ecu_node gw_runner gw_scenario gw_hal_inproc gw_hal_posix gw_hal_lockstep)
set_target_properties(gw_ecu_heap_test PROPERTIES ENABLE_EXPORTS ON)

gw_test(gw_task_stacks_test SOURCES task_stacks_test.cpp
  DEPS gw_ecu_main gw_ecu_node gw_runner gw_scenario gw_hal_inproc gw_hal_posix gw_hal_lockstep)

# Fixed workloads for callgrind instruction counts (tools/callgrind_tasks.py).
gw_executable(gw_instr_workload SOURCES instr_workload.cpp
  DEPS gw_ecu_node gw_runner gw_scenario gw_hal_inproc gw_hal_posix gw_hal_lockstep)
# Callgrind counts of a fixed workload are equal in two runs (machine-load independent).
# Valgrind cannot run a sanitizer build: registered in the release (non-sanitized) build.
if(NOT GREENWAVE_SANITIZE)
  add_test(NAME profiling.callgrind_repeatable
    COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/tools/callgrind_tasks.py
            --workload $<TARGET_FILE:gw_instr_workload> --repeat-check --releases 30 --source ${PROJECT_SOURCE_DIR})
endif()

# greenwave profile on a short bus run: the table, PASS/FAIL against the task table, heap and
# stacks per ECU, the histogram figure; bad RUN_DIRs refused with a message.
add_test(NAME profiling.profile_command
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/profile_command_test.py
          $<TARGET_FILE:greenwave> ${PROJECT_SOURCE_DIR}/tests/bus_run/short.toml ${PROJECT_SOURCE_DIR}/tools/plot_exec_histogram.py)
set_tests_properties(profiling.profile_command PROPERTIES TIMEOUT 300)
# The noise probe runs, pins a thread per CPU and prints both rows (unlabelled, labelled) per
# CPU; a bad option is refused with exit 2.
add_test(NAME profiling.noise_probe_runs COMMAND $<TARGET_FILE:greenwave-noise-probe> --seconds 1)
set_tests_properties(profiling.noise_probe_runs PROPERTIES
  PASS_REGULAR_EXPRESSION "noise probe: 1 s per CPU.*\n *0 +yes +unlabel\\..*\n *0 +yes +labelled")
add_test(NAME profiling.noise_probe_refuses_bad_option
  COMMAND sh -c "\"$1\" --seconds soon 2>&1; echo rc=$?" sh $<TARGET_FILE:greenwave-noise-probe>)
set_tests_properties(profiling.noise_probe_refuses_bad_option PROPERTIES
  PASS_REGULAR_EXPRESSION "--seconds: expected a number > 0.*rc=2")

# The ECU image on the target (docs/target.md): QEMU's mps2-an500 (Cortex-M7) boots the
# images of the cortex-m7 preset (tools/run_tests.sh builds it first). CTest label `target`.
gw_executable(target_plan_check SOURCES target_plan_check.cpp DEPS gw_target gw_ecu_app gw_runner gw_scenario)
add_test(NAME target.plan_paper_I_vehicle1 COMMAND target_plan_check paper-I 1)
set_tests_properties(target.plan_paper_I_vehicle1 PROPERTIES TIMEOUT 900 LABELS target
  ENVIRONMENT "GREENWAVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_test(NAME target.plan_paper_II_vehicle1 COMMAND target_plan_check paper-II 1)
set_tests_properties(target.plan_paper_II_vehicle1 PROPERTIES TIMEOUT 900 LABELS target
  ENVIRONMENT "GREENWAVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# A 5-vehicle platoon with vehicle 1 on the target against the all-host run.
add_test(NAME target.platoon_short_vehicle1
  COMMAND ${GREENWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/target_platoon_test.py $<TARGET_FILE:greenwave>
          ${PROJECT_SOURCE_DIR}/tests/bus_run/short.toml 1)
set_tests_properties(target.platoon_short_vehicle1 PROPERTIES TIMEOUT 1500 LABELS target)

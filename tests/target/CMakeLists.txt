# The ECU image on the target (docs/target.md): QEMU's mps2-an500 (Cortex-M7) boots the
# images of the cortex-m7 preset (tools/run_tests.sh builds it first). CTest label `target`.
gw_executable(target_plan_check SOURCES target_plan_check.cpp DEPS gw_target gw_ecu_app gw_runner gw_scenario)
add_test(NAME target.plan_paper_I_vehicle1 COMMAND target_plan_check paper-I 1)
set_tests_properties(target.plan_paper_I_vehicle1 PROPERTIES TIMEOUT 900 LABELS target
  ENVIRONMENT "GREENWAVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_test(NAME target.plan_paper_II_vehicle1 COMMAND target_plan_check paper-II 1)
set_tests_properties(target.plan_paper_II_vehicle1 PROPERTIES TIMEOUT 900 LABELS target
  ENVIRONMENT "GREENWAVE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

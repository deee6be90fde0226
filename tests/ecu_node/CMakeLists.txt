# EcuNode against a test host on inproc channels (the test plays the host simulator).
gw_test(gw_ecu_node_test SOURCES ecu_node_test.cpp ecu_node_plan_test.cpp profile_table_test.cpp
  DEPS gw_ecu_node gw_runner gw_scenario gw_hal_inproc gw_hal_posix)

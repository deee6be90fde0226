gw_test(scenario_test SOURCES scenario_loader_test.cpp DEPS gw_scenario gw_cli)

gw_test(strategy_units_test SOURCES strategy_units_test.cpp DEPS gw_strategy)
gw_test(paper_scenarios_test SOURCES paper_scenarios_test.cpp DEPS gw_runner gw_scenario)
gw_benchmark(platoon_run_bench SOURCES platoon_run_bench.cpp DEPS gw_runner gw_scenario)
gw_test(platoon_window_test SOURCES platoon_window_test.cpp DEPS gw_runner gw_scenario gw_strategy)

gw_test(strategy_units_test SOURCES strategy_units_test.cpp DEPS gw_strategy)
gw_test(paper_scenarios_test SOURCES paper_scenarios_test.cpp DEPS gw_runner gw_scenario)
gw_benchmark(platoon_run_bench SOURCES platoon_run_bench.cpp DEPS gw_runner gw_scenario)
gw_test(platoon_window_test SOURCES platoon_window_test.cpp DEPS gw_runner gw_scenario gw_strategy)
# The stop-line guard of EcuApp: a late follower stops at the light and leads from there.
gw_test(stop_guard_test SOURCES stop_guard_test.cpp DEPS gw_runner gw_scenario)

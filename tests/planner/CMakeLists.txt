# Host-side reference solvers (textbook DP, exact (v, t) DP, brute force) for tests and bench.
gw_host_library(gw_planner_reference SOURCES reference_dp.cpp DEPS gw_planner)
gw_test(planner_optimality_test SOURCES dp_optimality_test.cpp DEPS gw_planner_reference)
gw_test(planner_paper_route_test SOURCES dp_paper_route_test.cpp DEPS gw_planning gw_scenario)
gw_benchmark(planner_bench SOURCES planner_bench.cpp DEPS gw_planner_reference gw_planning gw_scenario)
gw_test(planner_time_limits_test SOURCES dp_time_limits_test.cpp DEPS gw_planner_reference gw_planning gw_scenario)

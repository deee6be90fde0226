# The time-price-class planner the firmware used before, host-side only: planner_bench runs the
# old and the new planner in the same run.
gw_host_library(gw_planner_legacy SOURCES legacy/legacy_dp_planner.cpp legacy/legacy_dp_sweep.cpp
  legacy/legacy_dp_backtrack.cpp legacy/legacy_class_speeds.cpp legacy/legacy_stop_fallback.cpp DEPS gw_planner)
# Host-side reference solvers (textbook DP, exact (v, t) DP, brute force) for tests and bench.
gw_host_library(gw_planner_reference SOURCES reference_dp.cpp DEPS gw_planner gw_planner_legacy)
gw_test(planner_optimality_test SOURCES dp_optimality_test.cpp DEPS gw_planner_reference)
gw_test(planner_paper_route_test SOURCES dp_paper_route_test.cpp DEPS gw_planning gw_scenario)
gw_benchmark(planner_bench SOURCES planner_bench.cpp DEPS gw_planner_reference gw_planning gw_scenario gw_runner fmt::fmt)
gw_test(planner_time_limits_test SOURCES dp_time_limits_test.cpp DEPS gw_planner_reference gw_planning gw_scenario)
gw_test(planner_dual_ascent_test SOURCES dual_ascent_test.cpp DEPS gw_planner gw_planning gw_scenario)
gw_test(planner_certificate_test SOURCES dp_certificate_test.cpp DEPS gw_planner_reference gw_planning gw_scenario gw_runner fmt::fmt)
gw_test(planner_window_reachability_test SOURCES window_reachability_test.cpp DEPS gw_planner)
gw_test(plan_command_test SOURCES plan_command_test.cpp DEPS gw_planning gw_scenario fmt::fmt)

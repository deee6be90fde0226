# DP eco-driving planner (paper §3.1, eq. 6): fixed-memory, sliceable firmware solver, and its
# certified lower bound (dual_bound: not part of the ECU image, but firmware-clean as well).
gw_firmware_library(gw_planner SOURCES dp_planner.cpp dp_backtrack.cpp dp_dual_round.cpp priced_pass.cpp price_search.cpp route_grid.cpp
  transition_table.cpp stop_fallback.cpp step_cost.cpp plan_result.cpp dual_ascent.cpp dual_bound.cpp window_reachability.cpp short_route_search.cpp
  DEPS gw_model)

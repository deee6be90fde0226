# DP eco-driving planner (paper §3.1, eq. 6): fixed-memory, sliceable firmware solver.
gw_firmware_library(gw_planner SOURCES dp_planner.cpp dp_sweep.cpp dp_backtrack.cpp class_speeds.cpp stop_fallback.cpp step_cost.cpp plan_result.cpp
  DEPS gw_model)

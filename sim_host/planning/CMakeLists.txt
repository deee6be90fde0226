# Host glue of the DP planner: scenario → PlanningProblem, and the `greenwave plan` command.
gw_host_library(gw_planning SOURCES planning_problem_builder.cpp plan_command.cpp
  DEPS gw_planner gw_scenario gw_runner fmt::fmt)

// Host-side reference solvers for the firmware DP planner (tests and benchmark only):
//  - textbook_dp: the same speed × time-class DP written the straightforward way (heap
//    vectors, doubles, the step cost evaluated inside the loop, no transition table). It must
//    return the firmware's cost exactly; the benchmark times it for the speed-up.
//  - exact_vt_dp: Bellman DP over (speed, absolute time bin of width time_bin_s) — no time
//    classes, so with a fine bin it converges to the continuous-time optimum; the benchmark
//    reports the firmware's gap to it on a reduced grid of the paper route.
//  - brute_force: enumerates every grid-speed sequence (tiny instances only).
//  - green_vt_dp: the planner's own problem (every light reached in green, t_min at the
//    points, t_max) solved over (speed, absolute time bin), keeping in each bin the cheapest
//    label with its exact time. Labels whose cost plus a cost-to-go lower bound (a backward
//    DP without time constraints) exceed a known feasible plan's cost are dropped, so its
//    work follows the gap, not the route. With a fine bin it is the grid optimum up to merges
//    of labels less than one bin apart; the bench reports it beside the planner and the bound.
#pragma once

#include "firmware/planner/planning_problem.hpp"

namespace gw::fw::reference {

struct ReferenceResult {
  bool feasible = false;
  double cost = 0.0;
  double end_time_s = 0.0;
  unsigned long long transitions = 0;
};

ReferenceResult textbook_dp(const PlanningProblem& p);
ReferenceResult exact_vt_dp(const PlanningProblem& p, double time_bin_s);
ReferenceResult brute_force(const PlanningProblem& p);

struct GreenVtResult {
  bool feasible = false;
  double cost = 0.0;
  double end_time_s = 0.0;
  unsigned long long transitions = 0;
  unsigned long long labels = 0;       // labels created over all stages
  unsigned long long peak_labels = 0;  // largest live label count of one stage
};
// upper_bound: the cost of a known feasible plan (labels above it are dropped); +inf for none.
GreenVtResult green_vt_dp(const PlanningProblem& p, double time_bin_s, double upper_bound);
// The same over the feasible plans only: every light reached in green (hard), t_min, t_max.
ReferenceResult brute_force_green(const PlanningProblem& p);

}  // namespace gw::fw::reference

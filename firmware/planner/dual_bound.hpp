// A proven lower bound on the cost of every feasible plan of a planning problem on the
// planner's grid: every speed sequence on the grid that meets the acceleration and speed
// limits, reaches each light in one of its green windows (as the problem gives them, i.e.
// shrunk by the margin), no earlier than t_min at each light's point, and the route end by t_max.
//
// Weak duality of the Lagrangian relaxation (Held–Karp style): for fixed windows [a_ℓ, b_ℓ)
// and any multipliers ν_ℓ (and ν_end ≥ 0 for t_max),
//   L(ν) = min over all grid paths of [Σ c_k + Σ_ℓ ν_ℓ·T_ℓ + ν_end·T_N]
//          − Σ_ℓ h_ℓ(ν_ℓ) − ν_end·t_max,   h_ℓ(ν) = ν·b_ℓ if ν > 0, ν·a_ℓ if ν ≤ 0,
// is ≤ the cost of every path whose arrivals lie in those windows, because each added term
// ν_ℓ·T_ℓ − h_ℓ(ν_ℓ) = ν⁺(T − b) + ν⁻(a − T) is ≤ 0 for such a path. The inner minimum is one
// exact 2-D (point, speed) DP with a time price per segment (PricedPass in pure mode, no
// label checks, so nothing is approximated). A branch and bound over the lights' windows, in
// route order, covers every combination: a node fixes the windows of the first d lights and
// drops the constraints of the others (a relaxation, so its L bounds all its completions);
// each node's windows are checked and narrowed by interval reachability
// (window_reachability.hpp): a combination no grid path can meet holds no plan and is
// dropped, and the windows of the lights fixed so far shrink to the arrival range the paths in
// them can have (a stronger dual, still valid); the next light's windows are enumerated within
// its reachable range. A node whose bound reaches the incumbent (the planner's cost) is pruned. The result is the
// minimum over the leaves and the pruned nodes. The per-point t_min between lights is dropped
// (a relaxation: the bound stays valid, only weaker where it binds).
//
// Multipliers per node: ascent along a set of directions (each ν_ℓ, each segment price, the
// subgradient), each by 1-D maximisation of the concave piecewise-linear L (tangent
// intersections of the bracket ends, else bisection). Any ν gives a valid bound; a loose
// maximisation only makes it weaker.
//
// Fixed memory, no heap; not part of the ECU image (greenwave plan, planner_bench, tests).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/planner/dual_ascent.hpp"
#include "firmware/planner/planner_config.hpp"
#include "firmware/planner/planning_problem.hpp"
#include "firmware/planner/priced_pass.hpp"
#include "firmware/planner/route_grid.hpp"
#include "firmware/planner/transition_table.hpp"
#include "firmware/planner/window_reachability.hpp"

namespace gw::fw {

struct BoundResult {
  bool valid = false;       // false: the problem is invalid
  double bound = 0.0;       // ≤ the cost of every feasible grid plan (+inf: none exists)
  double fixed_cost = 0.0;  // the part every plan pays: β·M(v0) of the first step (eq. 6)
  int nodes = 0;            // branch-and-bound nodes evaluated
  int passes = 0;           // priced 2-D DP passes run
  int empty = 0;            // window combinations dropped because no grid path meets them
  // The node the bound comes from (the weakest window combination): its depth (lights with a
  // window fixed, in position order) and those windows. depth 0: the root.
  int weakest_depth = 0;
  std::array<ArrivalWindow, kMaxLights> weakest{};
};

// The part of eq. (6) that no plan can change: the first step's mobility term β·M(v0)
// (M depends on the start speed only). Route-dependent cost = cost − fixed_cost.
double fixed_plan_cost(const PlanningProblem& p);

// (cost − bound) / (bound − fixed_cost), the gap on the route-dependent cost.
double route_dependent_gap(double cost, double bound, double fixed_cost);

class DualBound {
 public:
  // incumbent: the cost of a known feasible plan (for pruning; +inf if none). hint_nu and
  // hint_arrival: the planner's multipliers and arrival times per light (position order), a
  // warm start for the window the plan uses; may be null.
  const BoundResult& compute(const PlanningProblem& p, double incumbent, const double* hint_nu,
                             const double* hint_arrival);
  const BoundResult& result() const { return result_; }

 private:
  using Multipliers = DualMultipliers;
  double maximise(Multipliers& nu, int fixed, double stop_at);
  // Reachability of depth d's windows; narrows them. False: no grid path meets them.
  bool narrow(int depth);
  // The index-th window of `light` that the reachable range [lo, hi] at its point meets.
  bool window(int light, int index, double lo, double hi, ArrivalWindow& w) const;

  PlanningProblem problem_{};
  RouteGrid grid_{};
  TransitionTable table_{};
  PricedPass pass_{};
  std::array<double, kMaxSteps + 1> t_min_{};
  DualAscent ascent_{};
  WindowReachability reach_{};
  // Per depth d (the first d lights' windows fixed): those windows, narrowed, and the
  // reachable arrival range at every light.
  std::array<std::array<ArrivalWindow, kMaxLights>, kMaxLights + 1> fixed_{};
  std::array<ReachResult, kMaxLights + 1> range_{};
  std::array<double, kMaxLights> hint_{};
  std::array<double, kMaxLights> hint_arrival_{};
  bool have_hint_ = false;
  BoundResult result_{};
};

}  // namespace gw::fw

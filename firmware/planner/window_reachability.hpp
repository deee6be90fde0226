// Interval reachability of a window combination: which arrival times a grid path can have at
// every light, given green windows for the first `fixed` lights (position order).
//
// Per (point k, speed v) the pass keeps one interval [E, L] that contains the arrival time of
// every grid path reaching that state within the limits: E is the minimum and L the maximum of
// the predecessors' E + Δt and L + Δt over the valid steps into v, then cut at each point by
// t_limit,k (the route end by t_max at top speed), at a light's point by its t_min and, for a
// fixed light, by its window [a, b). The reachable set of a state lies inside its interval
// (by induction over k: a union of shifted subsets is inside the shifted hull, and the cuts
// are the constraints themselves), so
//   - no live state at some point proves that no feasible plan meets the windows;
//   - every feasible plan in the windows arrives at light ℓ in [earliest_ℓ, latest_ℓ], so the
//     windows may be narrowed to that range without losing a plan.
// It is a relaxation: a non-empty result does not prove that a plan exists.
//
// The pass runs at once (host bound) or one stage per call (the planner's work unit); fixed
// memory, no heap.
#pragma once

#include <array>

#include "firmware/planner/dual_ascent.hpp"
#include "firmware/planner/planner_config.hpp"
#include "firmware/planner/route_grid.hpp"
#include "firmware/planner/transition_table.hpp"

namespace gw::fw {

struct ReachResult {
  bool feasible = false;                     // some state at the route end is live
  std::array<double, kMaxLights> earliest{};  // per light (position order): range of the live
  std::array<double, kMaxLights> latest{};    // states' intervals at its point
};

// Narrows windows w[0 … n) to the reachable arrival range of r (feasible). Every plan in the
// windows arrives in [earliest, latest]; arrivals are < b and ≤ latest, and the dual needs
// only T ≤ b, so b = latest is valid.
void narrow_to_reach(const ReachResult& r, ArrivalWindow* w, int n);

class WindowReachability {
 public:
  // windows: the first `fixed` lights' windows; copied.
  void begin(const RouteGrid& grid, const TransitionTable& table, const ArrivalWindow* windows, int fixed);
  // Stage k (point k → k+1), k = 0 … steps − 1 in order.
  void stage(int k);
  // After the last stage.
  const ReachResult& finish();
  // All stages at once.
  const ReachResult& run(const RouteGrid& grid, const TransitionTable& table, const ArrivalWindow* windows, int fixed);

 private:
  void cut(int point, int row);

  const RouteGrid* grid_ = nullptr;
  const TransitionTable* table_ = nullptr;
  std::array<ArrivalWindow, kMaxLights> windows_{};
  int fixed_ = 0;
  bool dead_ = false;  // some point had no live state
  std::array<std::array<double, kMaxVelocityPoints>, 2> lo_{};
  std::array<std::array<double, kMaxVelocityPoints>, 2> hi_{};
  ReachResult result_{};
};

}  // namespace gw::fw

// The discretised route of one planning problem (paper eq. 6): distance points s0 + k·ds, the
// speed grid, the lights on the route in position order, and the per-point time limits. Shared
// by the planner's forward passes and the lower bound, so both see the same grid.
#pragma once

#include <array>

#include "firmware/model/signal_timing.hpp"
#include "firmware/planner/planner_config.hpp"
#include "firmware/planner/planning_problem.hpp"

namespace gw::fw {

// The grid point of a light at position_m on a grid from s0_m at ds_m (nearest point, halves
// away from zero). Everything that places a value at a light's point uses this rule.
int light_point_index(double position_m, double s0_m, double ds_m);

struct RouteGrid {
  const PlanningProblem* problem = nullptr;
  int steps = 0;  // points 0 … steps
  int nv = 0;     // speeds 0, dv, …, (nv − 1)·dv
  double dv = 0.1;
  double v_top = 0.0;
  // Lights on the route (point 1 … steps), in position order.
  int light_count = 0;
  std::array<int, kMaxLights> light_point{};
  std::array<int, kMaxLights> light_index{};  // index into problem->lights
  // Per-point minimum arrival time (eq. 6, t ≥ t_min,k): entry k for 1 ≤ k < t_min_count.
  const double* t_min = nullptr;
  int t_min_count = 0;

  // Validates the problem against the capacities and lays out the grid. False: invalid.
  bool build(const PlanningProblem& p, const double* t_min_copy, int t_min_count_in);

  const gw::model::SignalTiming& light(int order) const { return problem->lights[static_cast<std::size_t>(light_index[static_cast<unsigned>(order)])]; }
  // Highest grid speed allowed at point k.
  int speed_limit_index(int point) const;
  // Order index of the light at point k, or −1.
  int light_at(int point) const {
    for (int l = 0; l < light_count; ++l) {
      if (light_point[static_cast<unsigned>(l)] == point) return l;
    }
    return -1;
  }
  // Segment of step k (point k → k+1): the number of lights at points ≤ k. Segment s is
  // priced by the multipliers of the lights ahead of it (price_search.hpp).
  int segment_of_step(int k) const {
    int s = 0;
    while (s < light_count && light_point[static_cast<unsigned>(s)] <= k) ++s;
    return s;
  }
  double t_min_at(int point) const { return point >= 1 && point < t_min_count ? t_min[static_cast<unsigned>(point)] : -1e300; }
  // Latest label at point k from which the route end is still reachable by t_max at top speed.
  double t_limit_at(int point) const { return problem->t_max_s - (steps - point) * problem->ds_m / v_top; }
};

}  // namespace gw::fw

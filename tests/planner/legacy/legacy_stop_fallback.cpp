// Stop-safe fallback of the DP planner: a constant deceleration that brings the vehicle to
// rest one step before the stop position (a light's stop line), never through it if a_min
// allows. Used when no plan reaches every light in green (or the route end within t_max).
#include <cmath>

#include "tests/planner/legacy/legacy_dp_planner.hpp"
#include "firmware/planner/step_cost.hpp"

namespace gw::fw::legacy {

void TimeClassDpPlanner::make_stop_fallback(double stop_position_m) {
  const PlanningProblem& p = problem_;
  const double ds = p.ds_m;
  const double v0 = p.v0_mps;
  // Kinematics at constant a: v² = v0² + 2·a·d → a = −v0²/(2·d) to stop within d.
  const double distance = stop_position_m - ds - p.s0_m;
  double a = p.a_min_mps2;
  if (distance > 0.0) {
    const double needed = -v0 * v0 / (2.0 * distance);
    if (needed > a) a = needed;
  }
  result_.s0_m = p.s0_m;
  result_.ds_m = ds;
  result_.v_mps[0] = v0;
  result_.t_s[0] = p.t0_s;
  result_.cost.energy_wh = 0.0;
  result_.cost.mobility = 0.0;
  result_.cost.comfort = 0.0;
  result_.cost.penalty = 0.0;
  result_.cost.red_arrivals = 0;
  int k = 0;
  double v = v0;
  while (v > 0.0 && k < kMaxSteps) {
    // Rounding leaves a few ulps of v² at the planned stop point: treat that as rest.
    const double v_sq_raw = v * v + 2.0 * a * ds;
    const double v_sq = v_sq_raw > 1e-9 ? v_sq_raw : 0.0;
    const double v_next = v_sq > 0.0 ? std::sqrt(v_sq) : 0.0;
    // Stopping inside the step: it takes v/|a|, not 2·ds/v.
    const double dt = v_sq > 0.0 ? 2.0 * ds / (v + v_next) : v / -a;
    const StepTerms s = step_terms(p, v, v_next);
    result_.cost.energy_wh += s.energy_wh;
    result_.cost.mobility += s.mobility;
    result_.cost.comfort += s.comfort;
    result_.a_mps2[static_cast<unsigned>(k)] = v_sq > 0.0 ? a : -v * v / (2.0 * ds);
    ++k;
    result_.v_mps[static_cast<unsigned>(k)] = v_next;
    result_.t_s[static_cast<unsigned>(k)] = result_.t_s[static_cast<unsigned>(k - 1)] + dt;
    v = v_next;
  }
  result_.a_mps2[static_cast<unsigned>(k)] = 0.0;
  result_.point_count = k + 1;
  result_.cost.total = weighted_cost(p.weights, StepTerms{true, 0.0, 0.0, result_.cost.energy_wh,
                                                          result_.cost.mobility, result_.cost.comfort});
}

}  // namespace gw::fw::legacy

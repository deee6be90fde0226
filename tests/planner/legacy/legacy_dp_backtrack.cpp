// Back-track of the DP planner: the cheapest final state, its path through the back-pointers,
// the re-played profile, the cost breakdown and the light passes (or the stop-safe fallback).
#include <limits>

#include "tests/planner/legacy/legacy_dp_planner.hpp"
#include "firmware/planner/step_cost.hpp"

namespace gw::fw::legacy {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kEvaluateChunk = 256;
constexpr int kV = kMaxVelocityPoints;

unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

void TimeClassDpPlanner::backtrack() {
  const std::array<double, kStates>& cost = cost_[u(steps_ & 1)];
  final_state_ = -1;
  final_cost_ = kInf;
  for (int b = 0; b < kTimeClasses; ++b) {
    const LiveRange& live = live_[u(steps_ & 1)][u(b)];  // the row is valid in its live range
    for (int j = live.lo; j <= live.hi; ++j) {
      if (cost[u(b * kV + j)] < final_cost_) {
        final_cost_ = cost[u(b * kV + j)];
        final_state_ = b * kV + j;
      }
    }
  }
  if (final_state_ < 0) {
    result_.status = PlanStatus::infeasible;
    double stop_at = problem_.route_length_m;
    for (int l = 0; l < static_cast<int>(problem_.lights.size()); ++l) {
      const double pos = problem_.lights[u(l)].position_m;
      if (pos > problem_.s0_m && pos < stop_at) stop_at = pos;
    }
    make_stop_fallback(stop_at);
    finish();
    return;
  }
  int j = final_state_ % kV;
  int b = final_state_ / kV;
  path_[u(steps_)] = static_cast<std::uint8_t>(j);
  for (int k = steps_ - 1; k >= 1; --k) {
    const unsigned state = u(b * kV + j);
    const int light = light_at_point(k + 1);
    j -= back_[u(k)][state] - kMaxSpeedOffset;
    if (light >= 0) b = light_back_[u(light)][state];
    path_[u(k)] = static_cast<std::uint8_t>(j);
  }
  // Re-play the path with the same table entries, so the times equal the DP's labels.
  result_.point_count = steps_ + 1;
  result_.s0_m = problem_.s0_m;
  result_.ds_m = problem_.ds_m;
  result_.v_mps[0] = problem_.v0_mps;
  const StepTerms first = step_terms(problem_, problem_.v0_mps, path_[1] * dv_);
  result_.t_s[0] = problem_.t0_s;
  result_.t_s[1] = problem_.t0_s + first.dt_s;
  for (int k = 1; k <= steps_; ++k) {
    result_.v_mps[u(k)] = path_[u(k)] * dv_;
    if (k < steps_) {
      const int i = path_[u(k)];
      result_.t_s[u(k + 1)] = result_.t_s[u(k)] + dt_at(i, path_[u(k + 1)]);
    }
  }
  for (int k = 0; k < steps_; ++k) {
    const double v0 = result_.v_mps[u(k)];
    const double v1 = result_.v_mps[u(k + 1)];
    result_.a_mps2[u(k)] = (v1 * v1 - v0 * v0) / (2.0 * problem_.ds_m);
  }
  result_.a_mps2[u(steps_)] = 0.0;
  result_.cost = PlanCost{};
  phase_ = Phase::evaluate;
}

// Cost breakdown of the chosen profile, 256 steps per work unit.
void TimeClassDpPlanner::evaluate_chunk() {
  const int end = cursor_ + kEvaluateChunk < steps_ ? cursor_ + kEvaluateChunk : steps_;
  for (int k = cursor_; k < end; ++k) {
    const StepTerms s = step_terms(problem_, result_.v_mps[u(k)], result_.v_mps[u(k + 1)]);
    result_.cost.energy_wh += s.energy_wh;
    result_.cost.mobility += s.mobility;
    result_.cost.comfort += s.comfort;
  }
  cursor_ = end;
  if (cursor_ < steps_) return;
  result_.cost.total = final_cost_;
  (void)result_.lights.resize(problem_.lights.size());
  for (int l = 0; l < static_cast<int>(problem_.lights.size()); ++l) {
    LightPass& pass = result_.lights[u(l)];
    const gw::model::SignalTiming& light = problem_.lights[u(l)];
    pass = LightPass{};
    pass.step = light_points_[u(l)];
    if (pass.step < 0) continue;
    pass.arrival_s = result_.t_s[u(pass.step)];
    pass.green = light.is_green(pass.arrival_s);
    pass.green_start_s = light.next_green_start(pass.arrival_s);
    pass.green_end_s = pass.green_start_s + light.time_to_change(pass.green_start_s);
    if (!pass.green) {
      ++result_.cost.red_arrivals;
      result_.cost.penalty += problem_.weights.red_penalty;
    }
  }
  result_.optimal_cost = result_.cost;
  if (result_.cost.red_arrivals == 0) {
    result_.status = PlanStatus::optimal;
  } else {
    result_.status = PlanStatus::red_unavoidable;
    double stop_at = problem_.route_length_m;
    for (int l = 0; l < static_cast<int>(problem_.lights.size()); ++l) {
      const LightPass& pass = result_.lights[u(l)];
      if (pass.step >= 0 && !pass.green && problem_.lights[u(l)].position_m < stop_at) {
        stop_at = problem_.lights[u(l)].position_m;
      }
    }
    make_stop_fallback(stop_at);
  }
  finish();
}

void TimeClassDpPlanner::finish() {
  phase_ = Phase::done;
  state_ = LegacySolveState::done;
}

}  // namespace gw::fw::legacy

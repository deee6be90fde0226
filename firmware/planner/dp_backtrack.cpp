// Back-track of the DP planner: the best feasible pass's path, recovered block by block from
// its checkpoints (last block first), the re-played profile, the cost breakdown and the light
// passes.
#include <limits>

#include "firmware/planner/dp_planner.hpp"
#include "firmware/planner/step_cost.hpp"

namespace gw::fw {

namespace {
constexpr int kEvaluateChunk = 256;
constexpr double kInfCost = std::numeric_limits<double>::infinity();
unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

void DpPlanner::begin_backtrack(int bank, std::uint8_t* path) {
  bt_bank_ = bank;
  bt_path_ = path;
  path_j_ = banks_[u(bank)].final_j;
  path[u(grid_.steps)] = static_cast<std::uint8_t>(path_j_);
  // Blocks start at points 1, 1 + B, …; the last one ends at the route end.
  cursor_ = grid_.steps >= 2 ? (grid_.steps - 2) / kCheckpointStride : -1;
  bt_stage_ = -1;
  phase_ = Phase::backtrack;
  if (cursor_ < 0) after_backtrack();
}

// One work unit: the block's checkpoint restored, or one stage of its recomputation, or (after
// its last stage) the trace back through the block.
void DpPlanner::backtrack_block() {
  if (bt_stage_ < 0) {
    bt_first_ = pass_.begin_block(grid_, table_, banks_[u(bt_bank_)], cursor_);
    bt_last_ = bt_first_ + kCheckpointStride < grid_.steps ? bt_first_ + kCheckpointStride : grid_.steps;
    bt_stage_ = bt_first_;
    return;
  }
  if (bt_stage_ < bt_last_) {
    pass_.stage(bt_stage_++);
    return;
  }
  for (int k = bt_last_ - 1; k >= bt_first_; --k) {
    path_j_ = pass_.back(k, path_j_);
    bt_path_[u(k)] = static_cast<std::uint8_t>(path_j_);
  }
  bt_stage_ = -1;
  if (--cursor_ < 0) after_backtrack();
}

void DpPlanner::after_backtrack() {
  if (bt_path_ == path_.data()) {
    plan_cost_ = best_cost_;  // +inf when path_ is the bracket's infeasible far end
    if (near_bank_ >= 0) {
      begin_backtrack(near_bank_, near_path_.data());
      return;
    }
  } else {
    phase_ = Phase::splice;
    return;
  }
  end_round(PlanStatus::red_unavoidable);
}

double DpPlanner::path_step_cost(const std::uint8_t* path, int k, double& dt) const {
  if (k == 0) {
    const StepTerms s = step_terms(problem_, problem_.v0_mps, path[1] * grid_.dv);
    dt = s.dt_s;
    return weighted_cost(problem_.weights, s);
  }
  dt = table_.dt_of(path[u(k)], path[u(k + 1)]);
  return table_.cost_of(path[u(k)], path[u(k + 1)]);
}

// Splices of the feasible path Q (path_) and the near-miss P (near_path_): X up to point m,
// one valid step X[m] → Y[m+1], then Y, for (X, Y) = (P, Q) and (Q, P) and every m. A splice's
// arrivals behind m are Y's, shifted by the difference of the two at point m + 1. Where T(ν)
// jumps over the edge, P and Q differ along the whole stretch before the light, and moving m
// trades their arrival times and costs almost linearly, so the splice lands on the chord
// between them — where the bound lies. The cheapest splice that reaches every light in green,
// respects t_min at every point and t_max, and is cheaper than Q becomes the plan. One work
// unit: O(steps · lights) with no storage beyond the two paths.
void DpPlanner::splice() {
  const int n = grid_.steps;
  const int lights = grid_.light_count;
  std::array<const std::uint8_t*, 2> paths = {near_path_.data(), path_.data()};
  std::array<double, 2> total{};
  std::array<double, 2> end_time{};
  std::array<std::array<double, kMaxLights>, 2> arrival{};
  for (int x = 0; x < 2; ++x) {
    double c = 0.0;
    double t = problem_.t0_s;
    for (int k = 0; k < n; ++k) {
      double dt = 0.0;
      c += path_step_cost(paths[u(x)], k, dt);
      t += dt;
      const int l = grid_.light_at(k + 1);
      if (l >= 0) arrival[u(x)][u(l)] = t;
    }
    total[u(x)] = c;
    end_time[u(x)] = t;
  }
  double best = plan_cost_;
  int best_m = -1;
  int best_first = 0;
  for (int first = 0; first < 2; ++first) {
    const std::uint8_t* xp = paths[u(first)];
    const std::uint8_t* yp = paths[u(1 - first)];
    // m from the route end down, so every check is O(1): X's cost and time up to point m and
    // Y's up to point m + 1 are the totals less the suffixes, and t_min behind the join holds
    // on Y's shifted times iff the shift is at least need = max over points p ≥ m + 1 of
    // t_min(p) − t_Y(p).
    double sx_cost = 0.0;  // X's steps m … n − 1
    double sx_time = 0.0;
    double sy_cost = 0.0;  // Y's steps m + 1 … n − 1
    double sy_time = 0.0;
    double need = -kInfCost;
    double dt = 0.0;
    for (int m = n - 1; m >= 1; --m) {
      sx_cost += path_step_cost(xp, m, dt);
      sx_time += dt;
      if (m + 1 < n) {
        sy_cost += path_step_cost(yp, m + 1, dt);
        sy_time += dt;
      }
      const double ty = end_time[u(1 - first)] - sy_time;  // Y at point m + 1
      if (m + 1 < grid_.t_min_count) {
        const double gap = grid_.t_min_at(m + 1) - ty;
        if (gap > need) need = gap;
      }
      if (!table_.valid(xp[u(m)], yp[u(m + 1)])) continue;
      const double cx = total[u(first)] - sx_cost;
      const double tx = end_time[u(first)] - sx_time;
      const double cost = cx + table_.cost_of(xp[u(m)], yp[u(m + 1)]) + sy_cost;
      if (!(cost < best)) continue;
      const double t_join = tx + table_.dt_of(xp[u(m)], yp[u(m + 1)]);  // at point m + 1
      const double shift = t_join - ty;
      if (end_time[u(1 - first)] + shift > problem_.t_max_s || shift < need) continue;
      bool ok = true;
      for (int l = 0; l < lights && ok; ++l) {
        const int p = grid_.light_point[u(l)];
        const double t = p <= m ? arrival[u(first)][u(l)] : arrival[u(1 - first)][u(l)] + shift;
        ok = grid_.light(l).is_green(t) && t >= grid_.t_min_at(p);
      }
      if (!ok) continue;
      best = cost;
      best_m = m;
      best_first = first;
    }
  }
  splice_used_ = best_m >= 0;
  if (!splice_used_ && !(plan_cost_ < kInfCost)) {
    hard_window_pass();  // neither end nor any splice is feasible
    return;
  }
  if (splice_used_) {
    const std::uint8_t* xp = paths[u(best_first)];
    const std::uint8_t* yp = paths[u(1 - best_first)];
    if (xp != path_.data()) {
      for (int k = 0; k <= best_m; ++k) path_[u(k)] = xp[u(k)];
    } else {
      for (int k = best_m + 1; k <= n; ++k) path_[u(k)] = yp[u(k)];
    }
    plan_cost_ = best;
  }
  end_round(PlanStatus::red_unavoidable);
}

// Re-play the path with the same table entries, so the times equal the pass's labels.
void DpPlanner::replay_path() {
  const int steps = grid_.steps;
  result_.point_count = steps + 1;
  result_.s0_m = problem_.s0_m;
  result_.ds_m = problem_.ds_m;
  result_.v_mps[0] = problem_.v0_mps;
  const StepTerms first = step_terms(problem_, problem_.v0_mps, path_[1] * grid_.dv);
  result_.t_s[0] = problem_.t0_s;
  result_.t_s[1] = problem_.t0_s + first.dt_s;
  for (int k = 1; k <= steps; ++k) {
    result_.v_mps[u(k)] = path_[u(k)] * grid_.dv;
    if (k < steps) result_.t_s[u(k + 1)] = result_.t_s[u(k)] + table_.dt_of(path_[u(k)], path_[u(k + 1)]);
  }
  for (int k = 0; k < steps; ++k) {
    const double v0 = result_.v_mps[u(k)];
    const double v1 = result_.v_mps[u(k + 1)];
    result_.a_mps2[u(k)] = (v1 * v1 - v0 * v0) / (2.0 * problem_.ds_m);
  }
  result_.a_mps2[u(steps)] = 0.0;
  result_.cost = PlanCost{};
}

// Cost breakdown of the chosen profile, 256 steps per work unit.
void DpPlanner::evaluate_chunk() {
  const int steps = grid_.steps;
  const int end = cursor_ + kEvaluateChunk < steps ? cursor_ + kEvaluateChunk : steps;
  for (int k = cursor_; k < end; ++k) {
    const StepTerms s = step_terms(problem_, result_.v_mps[u(k)], result_.v_mps[u(k + 1)]);
    result_.cost.energy_wh += s.energy_wh;
    result_.cost.mobility += s.mobility;
    result_.cost.comfort += s.comfort;
  }
  cursor_ = end;
  if (cursor_ < steps) return;
  result_.cost.total = plan_cost_;
  result_.lights.clear();
  (void)result_.lights.resize(problem_.lights.size());
  for (int o = 0; o < grid_.light_count; ++o) {
    const auto l = static_cast<std::size_t>(grid_.light_index[u(o)]);
    LightPass& pass = result_.lights[l];
    const gw::model::SignalTiming& light = problem_.lights[l];
    pass.step = grid_.light_point[u(o)];
    pass.arrival_s = result_.t_s[u(pass.step)];
    pass.green = light.is_green(pass.arrival_s);
    pass.green_start_s = light.next_green_start(pass.arrival_s);
    if (pass.green) pass.green_start_s = light.cycle_start(pass.arrival_s);
    pass.green_end_s = pass.green_start_s + light.green_s;
    if (!pass.green) ++result_.cost.red_arrivals;
  }
  result_.optimal_cost = result_.cost;
  result_.status = PlanStatus::optimal;
  finish();
}

}  // namespace gw::fw

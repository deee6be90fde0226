// DpPlanner: problem latching, validation, the work-unit scheduler, the transition table and
// the class time prices. The sweep is in dp_sweep.cpp, the back-track in dp_backtrack.cpp.
#include "tests/planner/legacy/legacy_dp_planner.hpp"

#include <cmath>
#include <limits>

#include "tests/planner/legacy/legacy_class_speeds.hpp"
#include "firmware/planner/step_cost.hpp"

namespace gw::fw::legacy {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kBigSteps = 1 << 30;

unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

const PlanResult& TimeClassDpPlanner::solve(const PlanningProblem& problem) {
  start(problem);
  while (advance(kBigSteps) != LegacySolveState::done) {
  }
  return result_;
}

void TimeClassDpPlanner::start(const PlanningProblem& problem) {
  problem_ = problem;
  // t_min is copied now: the caller's array need not outlive start().
  problem_.t_min_s = nullptr;
  problem_.t_min_count = 0;
  t_min_count_ = 0;
  result_.status = PlanStatus::none;
  result_.point_count = 0;
  result_.cost = PlanCost{};
  result_.optimal_cost = PlanCost{};
  result_.lights.clear();
  transitions_ = 0;
  final_state_ = -1;
  final_cost_ = kInf;
  cursor_ = 0;
  state_ = LegacySolveState::running;
  if (!validate() || !latch_t_min(problem)) {
    result_.status = PlanStatus::invalid_problem;
    phase_ = Phase::done;
    state_ = LegacySolveState::done;
    return;
  }
  phase_ = Phase::table;
}

bool TimeClassDpPlanner::latch_t_min(const PlanningProblem& problem) {
  if (problem.t_min_count < 0 || (problem.t_min_count > 0 && problem.t_min_s == nullptr)) return false;
  const int n = problem.t_min_count < steps_ + 1 ? problem.t_min_count : steps_ + 1;
  for (int k = 0; k < n; ++k) {
    const double t = problem.t_min_s[u(k)];
    if (std::isnan(t)) return false;
    t_min_[u(k)] = k == 0 ? -kInf : t;
  }
  t_min_count_ = n;
  return true;
}

bool TimeClassDpPlanner::validate() {
  const PlanningProblem& p = problem_;
  if (p.motor_map == nullptr) return false;
  if (!(p.ds_m > 0.0) || !(p.velocity_step_mps > 0.0)) return false;
  if (!(p.a_max_mps2 > 0.0) || !(p.a_min_mps2 < 0.0) || !(p.weights.v_des_mps > 0.0)) return false;
  if (p.v0_mps < 0.0) return false;
  if (p.zone_count < 0 || p.zone_count > kMaxSpeedZones) return false;
  const double span = (p.route_length_m - p.s0_m) / p.ds_m;
  if (!(span > 0.0) || span > kMaxSteps) return false;
  steps_ = static_cast<int>(std::ceil(span - 1e-9));
  if (steps_ < 1 || steps_ > kMaxSteps) return false;
  // Top grid speed: the highest limit on the route.
  double v_cap = p.speed_limit_mps;
  for (int z = 0; z < p.zone_count; ++z) v_cap = std::fmax(v_cap, p.zones[u(z)].limit_mps);
  dv_ = p.velocity_step_mps;
  const double top = std::floor(v_cap / dv_ + 1e-9);
  if (!(top >= 1.0) || top + 1.0 > kMaxVelocityPoints) return false;
  nv_ = static_cast<int>(top) + 1;
  v_top_ = (nv_ - 1) * dv_;
  // One step may change speed by at most √(2·|a|·ds) (from standstill); the back-pointer
  // holds offsets up to kMaxSpeedOffset grid points.
  const double a_abs = std::fmax(p.a_max_mps2, -p.a_min_mps2);
  if (std::sqrt(2.0 * a_abs * p.ds_m) / dv_ > kMaxSpeedOffset - 1e-9) return false;
  for (int l = 0; l < static_cast<int>(p.lights.size()); ++l) {
    const gw::model::SignalTiming& light = p.lights[u(l)];
    if (!(light.green_s > 0.0) || light.red_s < 0.0) return false;
    const double point = std::round((light.position_m - p.s0_m) / p.ds_m);
    light_points_[u(l)] = (point >= 1.0 && point <= steps_) ? static_cast<int>(point) : -1;
  }
  return true;
}

int TimeClassDpPlanner::speed_index_limit(int point) const {
  const double limit = problem_.speed_limit_at(problem_.s0_m + point * problem_.ds_m);
  const double idx = std::floor(limit / dv_ + 1e-9);
  if (idx < 0.0) return -1;
  return idx > nv_ - 1 ? nv_ - 1 : static_cast<int>(idx);
}

int TimeClassDpPlanner::light_at_point(int point) const {
  for (int l = 0; l < static_cast<int>(problem_.lights.size()); ++l) {
    if (light_points_[u(l)] == point) return l;
  }
  return -1;
}

LegacySolveState TimeClassDpPlanner::advance(int max_work_units) {
  int budget = max_work_units;
  while (budget > 0 && phase_ != Phase::done) {
    --budget;
    switch (phase_) {
      case Phase::table:
        build_table_row(cursor_);
        if (++cursor_ == nv_) phase_ = Phase::prices;
        break;
      case Phase::prices:
        compute_prices();
        phase_ = Phase::first_step;
        break;
      case Phase::first_step:
        first_step();
        cursor_ = kTimeClasses;  // stage 1, class 0 (cursor = stage·classes + class)
        phase_ = steps_ > 1 ? Phase::sweep : Phase::backtrack;
        break;
      case Phase::sweep:
        sweep_class(cursor_ / kTimeClasses, cursor_ % kTimeClasses);
        if (++cursor_ == steps_ * kTimeClasses) phase_ = Phase::backtrack;
        break;
      case Phase::backtrack:
        backtrack();
        cursor_ = 0;
        break;
      case Phase::evaluate:
        evaluate_chunk();
        break;
      case Phase::done:
        break;
    }
  }
  if (phase_ == Phase::done) state_ = LegacySolveState::done;
  return state_;
}

// Row i of the transition table: every grid speed v_j reachable from v_i in one step. Rows are
// built in order i = 0, 1, …, so the per-offset valid ranges grow at their upper end.
void TimeClassDpPlanner::build_table_row(int i) {
  if (i == 0) {
    off_lo_.fill(static_cast<std::int16_t>(kMaxVelocityPoints));
    off_hi_.fill(-1);
    table_contiguous_ = true;
  }
  for (int off = -kMaxSpeedOffset; off <= kMaxSpeedOffset; ++off) {
    const int j = i + off;
    const unsigned slot = u(off + kMaxSpeedOffset);
    cost_table_[slot][u(i)] = kInf;
    dt_table_[slot][u(i)] = 0.0;
    if (j < 0 || j >= nv_) continue;
    const StepTerms s = step_terms(problem_, i * dv_, j * dv_);
    if (!s.valid) continue;
    cost_table_[slot][u(i)] = weighted_cost(problem_.weights, s);
    dt_table_[slot][u(i)] = s.dt_s;
    if (off_hi_[slot] < 0) {
      off_lo_[slot] = static_cast<std::int16_t>(i);
    } else if (off_hi_[slot] != i - 1) {
      table_contiguous_ = false;  // a gap: the sweep then checks every transition's time
    }
    off_hi_[slot] = static_cast<std::int16_t>(i);
  }
}

// Time prices of the classes. Cruising at v_j costs c(j) per step and takes ds/v_j; minimising
// c(v) + λ·ds/v gives c'(v) = λ·ds/v², so the price that makes v_t the best cruise speed is the
// central difference λ = (c(j_t+1) − c(j_t−1)) / (ds/v_{j_t−1} − ds/v_{j_t+1}).
void TimeClassDpPlanner::compute_prices() {
  lambda_.fill(0.0);
  if (nv_ < 4) return;
  auto cruise = [this](int j) { return cost_table_[u(kMaxSpeedOffset)][u(j)]; };
  int best = 1;
  for (int j = 2; j < nv_; ++j) {
    if (cruise(j) < cruise(best)) best = j;
  }
  const std::array<double, kTimeClasses> speeds = class_target_speeds(problem_, best * dv_, v_top_);
  for (int c = 1; c < kTimeClasses; ++c) {
    const double target = std::round(speeds[u(c)] / dv_);
    const int jt = target < 2.0 ? 2 : (target > nv_ - 2 ? nv_ - 2 : static_cast<int>(target));
    const double dc = cruise(jt + 1) - cruise(jt - 1);
    const double dt = problem_.ds_m / ((jt - 1) * dv_) - problem_.ds_m / ((jt + 1) * dv_);
    const double lambda = dc / dt;
    lambda_[u(c)] = std::isfinite(lambda) ? lambda : 0.0;
  }
}

}  // namespace gw::fw::legacy

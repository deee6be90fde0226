#include "firmware/planner/dp_planner.hpp"

#include <cmath>
#include <limits>

#include "firmware/planner/step_cost.hpp"

namespace gw::fw {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kEvaluateChunk = 256;
constexpr int kBigSteps = 1 << 30;

unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

const PlanResult& DpPlanner::solve(const PlanningProblem& problem) {
  start(problem);
  while (advance(kBigSteps) != SolveState::kDone) {
  }
  return result_;
}

void DpPlanner::start(const PlanningProblem& problem) {
  problem_ = problem;
  result_.status = PlanStatus::kNone;
  result_.point_count = 0;
  result_.cost = PlanCost{};
  result_.optimal_cost = PlanCost{};
  result_.light_count = 0;
  transitions_ = 0;
  final_state_ = -1;
  final_cost_ = kInf;
  cursor_ = 0;
  state_ = SolveState::kRunning;
  if (!validate()) {
    result_.status = PlanStatus::kInvalidProblem;
    phase_ = Phase::kDone;
    state_ = SolveState::kDone;
    return;
  }
  phase_ = Phase::kTable;
}

bool DpPlanner::validate() {
  const PlanningProblem& p = problem_;
  if (p.motor_map == nullptr) return false;
  if (!(p.ds_m > 0.0) || !(p.velocity_step_mps > 0.0) || !(p.time_class_width_s > 0.0)) return false;
  if (!(p.a_max_mps2 > 0.0) || !(p.a_min_mps2 < 0.0) || !(p.weights.v_des_mps > 0.0)) return false;
  if (p.v0_mps < 0.0 || p.light_count < 0 || p.light_count > kMaxLights) return false;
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
  inv_class_width_ = 1.0 / p.time_class_width_s;
  for (int l = 0; l < p.light_count; ++l) {
    const gw::model::SignalTiming& light = p.lights[u(l)];
    if (!(light.green_s > 0.0) || light.red_s < 0.0) return false;
    const double point = std::round((light.position_m - p.s0_m) / p.ds_m);
    light_points_[u(l)] = (point >= 1.0 && point <= steps_) ? static_cast<int>(point) : -1;
  }
  return true;
}

int DpPlanner::speed_index_limit(int point) const {
  const double limit = problem_.speed_limit_at(problem_.s0_m + point * problem_.ds_m);
  const double idx = std::floor(limit / dv_ + 1e-9);
  if (idx < 0.0) return -1;
  return idx > nv_ - 1 ? nv_ - 1 : static_cast<int>(idx);
}

int DpPlanner::light_at_point(int point) const {
  for (int l = 0; l < problem_.light_count; ++l) {
    if (light_points_[u(l)] == point) return l;
  }
  return -1;
}

int DpPlanner::time_class(double t, int point) const {
  const double earliest = problem_.t0_s + point * problem_.ds_m / v_top_;
  const double q = (t - earliest) * inv_class_width_;
  if (!(q > 0.0)) return 0;
  if (q >= kTimeClasses - 1) return kTimeClasses - 1;
  return static_cast<int>(q);
}

SolveState DpPlanner::advance(int max_work_units) {
  int budget = max_work_units;
  while (budget > 0 && phase_ != Phase::kDone) {
    --budget;
    switch (phase_) {
      case Phase::kTable:
        build_table_row(cursor_);
        if (++cursor_ == nv_) phase_ = Phase::kFirstStep;
        break;
      case Phase::kFirstStep:
        first_step();
        cursor_ = 1;
        phase_ = steps_ > 1 ? Phase::kSweep : Phase::kBacktrack;
        break;
      case Phase::kSweep:
        sweep_stage(cursor_);
        if (++cursor_ == steps_) phase_ = Phase::kBacktrack;
        break;
      case Phase::kBacktrack:
        backtrack();
        cursor_ = 0;
        break;
      case Phase::kEvaluate:
        evaluate_chunk();
        break;
      case Phase::kDone:
        break;
    }
  }
  if (phase_ == Phase::kDone) state_ = SolveState::kDone;
  return state_;
}

// Row i of the transition table: every grid speed v_j reachable from v_i in one step.
void DpPlanner::build_table_row(int i) {
  std::array<double, kFanWidth>& cost_row = cost_table_[u(i)];
  std::array<double, kFanWidth>& dt_row = dt_table_[u(i)];
  int lo = nv_;
  int hi = -1;
  for (int off = -kMaxSpeedOffset; off <= kMaxSpeedOffset; ++off) {
    const int j = i + off;
    const unsigned slot = u(off + kMaxSpeedOffset);
    cost_row[slot] = kInf;
    dt_row[slot] = 0.0;
    if (j < 0 || j >= nv_) continue;
    const StepTerms s = step_terms(problem_, i * dv_, j * dv_);
    if (!s.valid) continue;
    cost_row[slot] = weighted_cost(problem_.weights, s);
    dt_row[slot] = s.dt_s;
    if (j < lo) lo = j;
    hi = j;
  }
  j_lo_[u(i)] = static_cast<std::int16_t>(lo);
  j_hi_[u(i)] = static_cast<std::int16_t>(hi);
}

// Stage 0 leaves the exact (possibly off-grid) start speed v0, so it is priced directly.
void DpPlanner::first_step() {
  std::array<double, kStates>& cost = cost_[1];
  std::array<double, kStates>& time = time_[1];
  cost.fill(kInf);
  time.fill(0.0);
  const int j_max = speed_index_limit(1);
  const int light = light_at_point(1);
  const double t_limit = problem_.t_max_s - (steps_ - 1) * problem_.ds_m / v_top_;
  for (int j = 0; j <= j_max; ++j) {
    const StepTerms s = step_terms(problem_, problem_.v0_mps, j * dv_);
    ++transitions_;
    if (!s.valid) continue;
    const double t = problem_.t0_s + s.dt_s;
    if (t > t_limit) continue;
    double c = weighted_cost(problem_.weights, s);
    if (light >= 0 && !problem_.lights[u(light)].is_green(t)) c += problem_.weights.red_penalty;
    const unsigned idx = u(j * kTimeClasses + time_class(t, 1));
    if (c < cost[idx]) {
      cost[idx] = c;
      time[idx] = t;
    }
  }
}

void DpPlanner::sweep_stage(int k) {
  const std::array<double, kStates>& cost = cost_[u(k & 1)];
  const std::array<double, kStates>& time = time_[u(k & 1)];
  std::array<double, kStates>& next_cost = cost_[u((k + 1) & 1)];
  std::array<double, kStates>& next_time = time_[u((k + 1) & 1)];
  std::array<std::uint8_t, kStates>& back = back_[u(k)];
  next_cost.fill(kInf);
  const int i_max = speed_index_limit(k) < 0 ? -1 : speed_index_limit(k);
  const int j_max = speed_index_limit(k + 1);
  const int light = light_at_point(k + 1);
  const double red_penalty = problem_.weights.red_penalty;
  // Arrival no later than t_max even at top speed for the rest of the route.
  const double t_limit = problem_.t_max_s - (steps_ - k - 1) * problem_.ds_m / v_top_;
  const double earliest = problem_.t0_s + (k + 1) * problem_.ds_m / v_top_;
  std::uint64_t transitions = 0;
  for (int i = 0; i <= i_max; ++i) {
    const int lo = j_lo_[u(i)];
    const int hi = j_hi_[u(i)] < j_max ? j_hi_[u(i)] : j_max;
    if (lo > hi) continue;
    const double* cost_row = cost_table_[u(i)].data() + (kMaxSpeedOffset - i);
    const double* dt_row = dt_table_[u(i)].data() + (kMaxSpeedOffset - i);
    for (int b = 0; b < kTimeClasses; ++b) {
      const unsigned from = u(i * kTimeClasses + b);
      const double c0 = cost[from];
      if (c0 == kInf) continue;
      const double t0 = time[from];
      const int b_max = b + kMaxClassStep < kTimeClasses - 1 ? b + kMaxClassStep : kTimeClasses - 1;
      transitions += static_cast<std::uint64_t>(hi - lo + 1);
      for (int j = lo; j <= hi; ++j) {
        const double t = t0 + dt_row[j];
        if (t > t_limit) continue;
        double c = c0 + cost_row[j];
        if (light >= 0 && !problem_.lights[u(light)].is_green(t)) c += red_penalty;
        // Time class (see header); a path's delay never shrinks, so the class only grows.
        const double q = (t - earliest) * inv_class_width_;
        int cls = q > 0.0 ? (q >= kTimeClasses - 1 ? kTimeClasses - 1 : static_cast<int>(q)) : 0;
        cls = cls < b ? b : (cls > b_max ? b_max : cls);
        const unsigned to = u(j * kTimeClasses + cls);
        if (c < next_cost[to]) {
          next_cost[to] = c;
          next_time[to] = t;
          back[to] = static_cast<std::uint8_t>((j - i + kMaxSpeedOffset) | ((cls - b) << 6));
        }
      }
    }
  }
  transitions_ += transitions;
}

void DpPlanner::backtrack() {
  const std::array<double, kStates>& cost = cost_[u(steps_ & 1)];
  final_state_ = -1;
  final_cost_ = kInf;
  for (int s = 0; s < nv_ * kTimeClasses; ++s) {
    if (cost[u(s)] < final_cost_) {
      final_cost_ = cost[u(s)];
      final_state_ = s;
    }
  }
  if (final_state_ < 0) {
    result_.status = PlanStatus::kInfeasible;
    double stop_at = problem_.route_length_m;
    for (int l = 0; l < problem_.light_count; ++l) {
      const double pos = problem_.lights[u(l)].position_m;
      if (pos > problem_.s0_m && pos < stop_at) stop_at = pos;
    }
    make_stop_fallback(stop_at);
    finish();
    return;
  }
  int j = final_state_ / kTimeClasses;
  int b = final_state_ % kTimeClasses;
  path_[u(steps_)] = static_cast<std::uint8_t>(j);
  for (int k = steps_ - 1; k >= 1; --k) {
    const std::uint8_t packed = back_[u(k)][u(j * kTimeClasses + b)];
    j -= (packed & 63) - kMaxSpeedOffset;
    b -= packed >> 6;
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
      result_.t_s[u(k + 1)] = result_.t_s[u(k)] + dt_table_[u(i)][u(path_[u(k + 1)] - i + kMaxSpeedOffset)];
    }
  }
  for (int k = 0; k < steps_; ++k) {
    const double v0 = result_.v_mps[u(k)];
    const double v1 = result_.v_mps[u(k + 1)];
    result_.a_mps2[u(k)] = (v1 * v1 - v0 * v0) / (2.0 * problem_.ds_m);
  }
  result_.a_mps2[u(steps_)] = 0.0;
  result_.cost = PlanCost{};
  phase_ = Phase::kEvaluate;
}

// Cost breakdown of the chosen profile, 256 steps per work unit.
void DpPlanner::evaluate_chunk() {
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
  result_.light_count = problem_.light_count;
  for (int l = 0; l < problem_.light_count; ++l) {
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
    result_.status = PlanStatus::kOptimal;
  } else {
    result_.status = PlanStatus::kRedUnavoidable;
    double stop_at = problem_.route_length_m;
    for (int l = 0; l < problem_.light_count; ++l) {
      const LightPass& pass = result_.lights[u(l)];
      if (pass.step >= 0 && !pass.green && problem_.lights[u(l)].position_m < stop_at) {
        stop_at = problem_.lights[u(l)].position_m;
      }
    }
    make_stop_fallback(stop_at);
  }
  finish();
}

void DpPlanner::finish() {
  phase_ = Phase::kDone;
  state_ = SolveState::kDone;
}

}  // namespace gw::fw

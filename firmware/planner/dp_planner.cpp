// DpPlanner: problem latching, the work-unit scheduler, the passes of the price search and
// their bookkeeping. The forward pass is priced_pass.cpp, the back-track dp_backtrack.cpp, the
// dual round and the dual screening of the window neighbours dp_dual_round.cpp.
#include "firmware/planner/dp_planner.hpp"

#include <cmath>
#include <limits>

namespace gw::fw {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kBigSteps = 1 << 30;
// A round's plan this much (relative) below the kept one moves the neighbourhood to it.
constexpr double kRoundImprovement = 1e-9;

unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

const PlanResult& DpPlanner::solve(const PlanningProblem& problem) {
  start(problem);
  while (advance(kBigSteps) != SolveState::done) {
  }
  return result_;
}

void DpPlanner::start(const PlanningProblem& problem) {
  problem_ = problem;
  // t_min is copied now: the caller's array need not outlive start().
  problem_.t_min_s = nullptr;
  problem_.t_min_count = 0;
  result_.status = PlanStatus::none;
  result_.point_count = 0;
  result_.cost = PlanCost{};
  result_.optimal_cost = PlanCost{};
  result_.lights.clear();
  transitions_ = 0;
  passes_ = 0;
  best_bank_ = -1;
  near_bank_ = -1;
  far_bank_ = -1;
  best_cost_ = kInf;
  plan_cost_ = kInf;
  splice_used_ = false;
  polish_ = 0;
  kept_cost_ = kInf;
  kept_spliced_ = false;
  kept_multipliers_.fill(0.0);
  round_ = 0;
  next_round_ = 0;
  rounds_wanted_ = false;
  dual_done_ = false;
  dual_search_wanted_ = false;
  dual_search_done_ = false;
  screen_wanted_ = false;
  screen_next_ = 0;
  exhaustive_ = false;
  last_search_ = PassOutcome{};
  best_outcome_ = PassOutcome{};
  any_path_ = false;
  cursor_ = 0;
  state_ = SolveState::running;
  if (!grid_.build(problem_, t_min_.data(), 0) || !latch_t_min(problem) ||
      !table_.layout(problem_, grid_.nv, grid_.dv)) {
    result_.status = PlanStatus::invalid_problem;
    phase_ = Phase::done;
    state_ = SolveState::done;
    return;
  }
  grid_.t_min_count = problem_.t_min_count;
  phase_ = Phase::table;
}

bool DpPlanner::latch_t_min(const PlanningProblem& problem) {
  if (problem.t_min_count < 0 || (problem.t_min_count > 0 && problem.t_min_s == nullptr)) return false;
  const int n = problem.t_min_count < grid_.steps + 1 ? problem.t_min_count : grid_.steps + 1;
  for (int k = 0; k < n; ++k) {
    const double t = problem.t_min_s[u(k)];
    if (std::isnan(t)) return false;
    t_min_[u(k)] = k == 0 ? -kInf : t;
  }
  problem_.t_min_count = n;
  return true;
}

SolveState DpPlanner::advance(int max_work_units) {
  int budget = max_work_units;
  while (budget > 0 && phase_ != Phase::done) {
    --budget;
    switch (phase_) {
      case Phase::table:
        table_.fill_row(problem_, cursor_);
        if (++cursor_ == grid_.nv) {
          search_.begin(grid_, table_);
          begin_pass(search_.prices(), PassKind::search);
        }
        break;
      case Phase::pass:
        transitions_ += pass_.stage(cursor_);
        if (++cursor_ == grid_.steps) phase_ = Phase::update;
        break;
      case Phase::update:
        end_pass();
        break;
      case Phase::backtrack:
        backtrack_block();
        break;
      case Phase::splice:
        splice();
        break;
      case Phase::reach:
        reach_.stage(cursor_);
        if (++cursor_ == grid_.steps) after_reach();
        break;
      case Phase::short_route:
        if (!short_route_.advance()) after_short_route();
        break;
      case Phase::evaluate:
        evaluate_chunk();
        break;
      case Phase::done:
        break;
    }
  }
  if (phase_ == Phase::done) state_ = SolveState::done;
  return state_;
}

void DpPlanner::begin_pass(const PassPrices& prices, PassKind kind) {
  kind_ = kind;
  run_bank_ = 0;
  while (run_bank_ == best_bank_ || run_bank_ == near_bank_ || run_bank_ == far_bank_) ++run_bank_;
  pass_.begin(grid_, table_, prices, &banks_[u(run_bank_)]);
  ++passes_;
  cursor_ = 0;
  phase_ = Phase::pass;
}

void DpPlanner::end_pass() {
  const PassOutcome o = pass_.finish();
  banks_[u(run_bank_)].final_j = o.final_j;
  if (o.found) any_path_ = true;
  // The ascent's passes are pure (no t_max or t_min checks): their paths are not plans.
  if (kind_ != PassKind::ascent && kind_ != PassKind::screen && arrivals_feasible(grid_, o) && o.cost < best_cost_) {
    best_bank_ = run_bank_;
    best_cost_ = o.cost;
    best_outcome_ = o;
  }
  switch (kind_) {
    case PassKind::search: {
      last_search_ = o;
      const bool more = search_.update(o);
      if (search_.restarted()) near_bank_ = far_bank_ = -1;
      if (search_.took_infeasible_end() && run_bank_ != best_bank_) near_bank_ = run_bank_;
      if (search_.took_feasible_end() && run_bank_ != best_bank_) far_bank_ = run_bank_;
      if (more) {
        begin_pass(search_.prices(), PassKind::search);
      } else {
        after_search();
      }
      return;
    }
    case PassKind::polish:
      if (!polish_pass()) recover_best();
      return;
    case PassKind::ascent:
      if (ascent_.update(o)) {
        begin_pass(ascent_.prices(), PassKind::ascent);
      } else if (ascent_.reached_stop()) {
        plan_cost_ = kInf;  // the kept plan is within the tolerance of the dual value
        end_round(PlanStatus::red_unavoidable);
      } else {
        dual_search_wanted_ = true;
        dual_candidate_ = 0;
        dual_candidate_pass();
      }
      return;
    case PassKind::screen:
      if (ascent_.update(o)) {
        begin_pass(ascent_.prices(), PassKind::screen);
        return;
      }
      if (!ascent_.reached_stop() && ascent_.best_value() < screen_best_) {
        screen_best_ = ascent_.best_value();
        screen_best_windows_ = screen_windows_;
        screen_best_nu_ = ascent_.best_nu();
      }
      begin_screen_candidate();
      return;
    case PassKind::dual_primal:
      if (dual_candidate_ < kDualCandidates) {
        dual_candidate_pass();
      } else if (best_bank_ >= 0) {
        begin_backtrack(best_bank_, path_.data());
      } else {
        plan_cost_ = kInf;
        end_round(PlanStatus::red_unavoidable);
      }
      return;
    case PassKind::hard_windows:
      if (best_bank_ >= 0) {
        near_bank_ = far_bank_ = -1;
        begin_backtrack(best_bank_, path_.data());
      } else {
        plan_cost_ = kInf;
        end_round(any_path_ ? PlanStatus::red_unavoidable : PlanStatus::infeasible);
      }
      return;
  }
}

// The search is over: recover the best feasible path (and the near-miss, for the splice), or,
// without any feasible pass, ask for one with hard windows.
void DpPlanner::after_search() {
  if (best_bank_ >= 0) {
    if (search_.passes() <= kPolishAfterPasses || !polish_pass()) recover_best();
  } else if (near_bank_ >= 0 && far_bank_ >= 0) {
    // No feasible pass, but a bracket around the edge: a splice of its ends may be feasible.
    begin_backtrack(far_bank_, path_.data());
  } else {
    hard_window_pass();
  }
}

bool DpPlanner::polish_pass() {
  // Candidate 0: the search's final prices; candidate 1 + l: the uniform price that cruises to
  // light l's tuned edge (a path that spreads the wait over the whole route).
  while (polish_ <= grid_.light_count) {
    PassPrices p = search_.prices();
    const int c = polish_++;
    if (c > 0) {
      double lambda = 0.0;
      if (!search_.uniform_price_for(c - 1, lambda)) continue;
      p.segment.fill(lambda);
    }
    p.check_windows = true;
    begin_pass(p, PassKind::polish);
    return true;
  }
  return false;
}

void DpPlanner::recover_best() { begin_backtrack(best_bank_, path_.data()); }

void DpPlanner::hard_window_pass() {
  near_bank_ = far_bank_ = -1;
  PassPrices hard = search_.prices();
  hard.check_windows = true;
  begin_pass(hard, PassKind::hard_windows);
}

int DpPlanner::window_index(int l, double t) const {
  const gw::model::SignalTiming& s = grid_.light(l);
  const double n = std::floor((t - s.offset_s) / s.cycle_s());
  // In red: the window that follows.
  return static_cast<int>(n) + (s.is_green(t) ? 0 : 1);
}

bool DpPlanner::window_of(int l, int n, double& lo, double& hi) const {
  const gw::model::SignalTiming& s = grid_.light(l);
  const int point = grid_.light_point[u(l)];
  const double g0 = s.offset_s + n * s.cycle_s();
  const double t_min = grid_.t_min_at(point);
  lo = g0 > t_min ? g0 : t_min;
  hi = g0 + s.green_s;
  // Out of reach: it ends before the route's start plus the stretch at top speed, or starts
  // after the latest arrival that still makes t_max.
  const double earliest = problem_.t0_s + point * problem_.ds_m / grid_.v_top;
  return lo < hi && hi > earliest && lo <= grid_.t_limit_at(point);
}

bool DpPlanner::next_round() {
  if (!rounds_wanted_ || passes_ + kRoundPasses > kMaxSolvePasses) return false;
  while (next_round_ < 2 * grid_.light_count) {
    const int c = next_round_++;
    const int light = c / 2;
    assign_ = WindowAssignment{};
    bool ok = true;
    for (int l = 0; l <= light && ok; ++l) {
      const int n = first_window_[u(l)] + (l == light ? (c % 2 == 0 ? 1 : -1) : 0);
      ok = window_of(l, n, assign_.lo[u(l)], assign_.hi[u(l)]);
      assign_.set[u(l)] = true;
      if (ok && l > 0) ok = assign_.hi[u(l)] > assign_.lo[u(l - 1)];
    }
    if (!ok) continue;
    begin_round_search(nullptr);
    return true;
  }
  return false;
}

void DpPlanner::begin_round() {
  ++round_;
  best_bank_ = near_bank_ = far_bank_ = -1;
  best_cost_ = kInf;
  plan_cost_ = kInf;
  splice_used_ = false;
  polish_ = 0;
  best_outcome_ = PassOutcome{};
}

void DpPlanner::begin_round_search(const PassPrices* start) {
  begin_round();
  search_.begin(grid_, table_, &assign_, kRoundPasses, start);
  begin_pass(search_.prices(), PassKind::search);
}

void DpPlanner::centre_on_path() {
  replay_path();
  for (int l = 0; l < grid_.light_count; ++l) first_window_[u(l)] = window_index(l, result_.t_s[u(grid_.light_point[u(l)])]);
}

void DpPlanner::end_round(PlanStatus failure) {
  const bool improved = plan_cost_ < kept_cost_ - kRoundImprovement * (1.0 + std::fabs(kept_cost_));
  if (plan_cost_ < kept_cost_) {
    for (int k = 0; k <= grid_.steps; ++k) kept_path_[u(k)] = path_[u(k)];
    kept_cost_ = plan_cost_;
    kept_spliced_ = splice_used_;
    if (kind_ == PassKind::dual_primal) {
      for (int l = 0; l < kMaxLights; ++l) kept_multipliers_[u(l)] = ascent_.best_nu()[u(l)];
    } else {
      kept_multipliers_ = search_.multipliers();
    }
  }
  if (round_ > 0 && improved) {
    // A round found a cheaper plan: its windows are the new centre of the neighbourhood.
    centre_on_path();
    next_round_ = 0;
  }
  if (round_ == 0 && next_round_ == 0) {
    // After the free search: rounds if it was long or found nothing, around the windows its
    // plan (or, without one, its last pass) used.
    rounds_wanted_ = grid_.light_count > 0 && (search_.passes() > kPolishAfterPasses || !(kept_cost_ < kInf));
    if (rounds_wanted_) {
      if (kept_cost_ < kInf) {
        centre_on_path();
      } else {
        for (int l = 0; l < grid_.light_count; ++l) first_window_[u(l)] = window_index(l, last_search_.light_time[u(l)]);
      }
    }
  }
  pending_failure_ = failure;
  if (next_round() || dual_round() || dual_search_round() || screen_round()) return;
  after_rounds(failure);
}

void DpPlanner::after_rounds(PlanStatus failure) {
  pending_failure_ = failure;
  if (!ShortRouteSearch::applies(grid_)) {
    conclude(failure);
    return;
  }
  // The passes are over: a checkpoint bank's table holds the search's cost to go.
  short_route_.begin(grid_, table_, banks_[0].score, kept_cost_);
  phase_ = Phase::short_route;
}

void DpPlanner::after_short_route() {
  exhaustive_ = short_route_.exhaustive();
  if (short_route_.found() && short_route_.best_cost() < kept_cost_) {
    for (int k = 1; k <= grid_.steps; ++k) kept_path_[u(k)] = short_route_.best_path()[u(k)];
    kept_cost_ = short_route_.best_cost();
    kept_spliced_ = false;
  }
  conclude(pending_failure_);
}

void DpPlanner::conclude(PlanStatus failure) {
  if (!(kept_cost_ < kInf)) {
    fail(failure);
    return;
  }
  for (int k = 0; k <= grid_.steps; ++k) path_[u(k)] = kept_path_[u(k)];
  plan_cost_ = kept_cost_;
  splice_used_ = kept_spliced_;
  replay_path();
  cursor_ = 0;
  phase_ = Phase::evaluate;
}

void DpPlanner::fail(PlanStatus status) {
  result_.status = status;
  double stop_at = problem_.route_length_m;
  for (const gw::model::SignalTiming& light : problem_.lights)
    if (light.position_m > problem_.s0_m && light.position_m < stop_at) stop_at = light.position_m;
  make_stop_fallback(stop_at);
  result_.lights.clear();
  (void)result_.lights.resize(problem_.lights.size());
  finish();
}

void DpPlanner::finish() {
  phase_ = Phase::done;
  state_ = SolveState::done;
}

}  // namespace gw::fw

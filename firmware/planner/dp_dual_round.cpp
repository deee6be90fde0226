// The DP planner's dual round and dual screening (dp_planner.hpp): after the window rounds,
// the Lagrangian dual of the kept plan's windows is maximised and its best multipliers give
// candidate plans; the window neighbours the dual cannot rule out get a round of their own.
#include <array>
#include <limits>

#include "firmware/planner/dp_planner.hpp"
#include "firmware/planner/dual_bound.hpp"

namespace gw::fw {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

// Candidate c of the dual round: the pass with hard windows at the best multipliers scaled by
// kScale[c]. At the dual optimum several paths tie (L is not smooth there), and the label
// checks keep one per state; slightly lower or higher prices pick different ties.
void DpPlanner::dual_candidate_pass() {
  constexpr std::array<double, kDualCandidates> kScale = {1.0, 0.97, 1.03, 0.9, 1.1};
  DualMultipliers x = ascent_.best_nu();
  for (double& v : x) v *= kScale[u(dual_candidate_)];
  ++dual_candidate_;
  PassPrices hard = ascent_.prices_of(x);
  hard.check_time = true;
  hard.check_windows = true;
  begin_pass(hard, PassKind::dual_primal);
}

bool DpPlanner::dual_round() {
  if (dual_done_ || !(kept_cost_ < kInf) || grid_.light_count == 0) return false;
  dual_done_ = true;
  for (int k = 0; k <= grid_.steps; ++k) path_[u(k)] = kept_path_[u(k)];
  replay_path();
  std::array<ArrivalWindow, kMaxLights> w{};
  for (int l = 0; l < grid_.light_count; ++l) w[u(l)] = kept_window(l, 0.0);
  screen_wanted_ = true;
  begin_dual(w.data(), kept_start());
  return true;
}

ArrivalWindow DpPlanner::kept_window(int l, double cycles) const {
  const gw::model::SignalTiming& s = grid_.light(l);
  const int point = grid_.light_point[u(l)];
  const double g0 = s.cycle_start(result_.t_s[u(point)]) + cycles * s.cycle_s();
  const double t_min = grid_.t_min_at(point);
  return ArrivalWindow{g0 > t_min ? g0 : t_min, g0 + s.green_s};
}

DualMultipliers DpPlanner::kept_start() const {
  DualMultipliers start{};
  start.fill(0.0);
  for (int l = 0; l < grid_.light_count; ++l) start[u(l)] = kept_multipliers_[u(l)];
  return start;
}

double DpPlanner::dual_stop_at() const {
  // A dual value this close to the kept plan's cost proves it near-optimal for its windows.
  return kept_cost_ - kDualRoundTolerance * (kept_cost_ - fixed_plan_cost(problem_));
}

void DpPlanner::begin_dual(const ArrivalWindow* w, const DualMultipliers& start) {
  for (int l = 0; l < grid_.light_count; ++l) dual_windows_[u(l)] = w[l];
  ascent_.begin(grid_, dual_windows_.data(), grid_.light_count, start, dual_stop_at(), kDualRoundPasses);
  begin_round();
  begin_pass(ascent_.prices(), PassKind::ascent);
}

bool DpPlanner::screen_round() {
  // Only after a dual round over the kept windows that did not prove the plan.
  if (!screen_wanted_ || !dual_search_done_ || !(kept_cost_ < kInf)) return false;
  screen_wanted_ = false;
  screen_next_ = 0;
  screen_best_ = kInf;
  for (int k = 0; k <= grid_.steps; ++k) path_[u(k)] = kept_path_[u(k)];
  replay_path();
  begin_screen_candidate();
  return true;
}

void DpPlanner::begin_screen_candidate() {
  const int lights = grid_.light_count;
  while (screen_next_ < 2 * lights) {
    const int c = screen_next_++;
    const int moved = c / 2;
    const double shift = c % 2 == 0 ? 1.0 : -1.0;
    for (int l = 0; l < lights; ++l) screen_windows_[u(l)] = kept_window(l, l == moved ? shift : 0.0);
    if (!(screen_windows_[u(moved)].a < screen_windows_[u(moved)].b)) continue;
    reach_.begin(grid_, table_, screen_windows_.data(), lights);
    cursor_ = 0;
    phase_ = Phase::reach;
    return;
  }
  // Every neighbour screened: a full dual round on the most promising one.
  if (screen_best_ < kInf) {
    begin_dual(screen_best_windows_.data(), screen_best_nu_);
    dual_search_wanted_ = false;
    dual_search_done_ = false;
    return;
  }
  after_rounds(pending_failure_);
}

void DpPlanner::after_reach() {
  const ReachResult& r = reach_.finish();
  if (!r.feasible) {
    begin_screen_candidate();
    return;
  }
  narrow_to_reach(r, screen_windows_.data(), grid_.light_count);
  ascent_.begin(grid_, screen_windows_.data(), grid_.light_count, kept_start(), dual_stop_at(), kScreenPasses);
  begin_pass(ascent_.prices(), PassKind::screen);
}

bool DpPlanner::dual_search_round() {
  if (!dual_search_wanted_) return false;
  dual_search_wanted_ = false;
  dual_search_done_ = true;
  assign_ = WindowAssignment{};
  for (int l = 0; l < grid_.light_count; ++l) {
    assign_.set[u(l)] = true;
    assign_.lo[u(l)] = dual_windows_[u(l)].a;
    assign_.hi[u(l)] = dual_windows_[u(l)].b;
  }
  const PassPrices start = ascent_.prices_of(ascent_.best_nu());
  begin_round_search(&start);
  return true;
}

}  // namespace gw::fw

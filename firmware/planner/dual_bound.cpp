#include "firmware/planner/dual_bound.hpp"

#include <cmath>
#include <limits>

#include "firmware/planner/step_cost.hpp"

namespace gw::fw {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kUnlimitedPasses = 1 << 30;
unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

double fixed_plan_cost(const PlanningProblem& p) {
  const double m = p.ds_m / (p.v0_mps + 0.01) - p.ds_m / p.weights.v_des_mps;
  return p.weights.beta * m * m;
}

double route_dependent_gap(double cost, double bound, double fixed_cost) {
  const double base = bound - fixed_cost;
  if (!(base > 0.0)) return cost - bound <= 0.0 ? 0.0 : kInf;
  return (cost - bound) / base;
}

bool DualBound::window(int light, int index, double lo, double hi, ArrivalWindow& w) const {
  const gw::model::SignalTiming& s = grid_.light(light);
  const double cycle = s.cycle_s();
  // First window that ends after lo, then the index-th after it.
  const double n0 = std::floor((lo - s.offset_s) / cycle);
  const double g0 = s.offset_s + (n0 + index) * cycle;
  const double g1 = g0 + s.green_s;
  if (g0 > hi) return false;
  w.a = g0 > lo ? g0 : lo;  // every path arrives in [lo, hi]
  w.b = g1;
  return true;
}

bool DualBound::narrow(int depth) {
  std::array<ArrivalWindow, kMaxLights>& w = fixed_[u(depth)];
  const ReachResult& r = reach_.run(grid_, table_, w.data(), depth);
  range_[u(depth)] = r;
  if (!r.feasible) return false;
  narrow_to_reach(r, w.data(), depth);
  return true;
}

// Maximises L over ν for the windows of the first `fixed` lights, from nu (updated to the
// best point found): the ascent's passes run here at once.
double DualBound::maximise(Multipliers& nu, int fixed, double stop_at) {
  ascent_.begin(grid_, fixed_[u(fixed)].data(), fixed, nu, stop_at, kUnlimitedPasses);
  do {
    pass_.begin(grid_, table_, ascent_.prices(), nullptr);
    for (int k = 0; k < grid_.steps; ++k) pass_.stage(k);
    ++result_.passes;
  } while (ascent_.update(pass_.finish()));
  nu = ascent_.best_nu();
  return ascent_.best_value();
}

const BoundResult& DualBound::compute(const PlanningProblem& p, double incumbent, const double* hint_nu,
                                      const double* hint_arrival) {
  result_ = BoundResult{};
  problem_ = p;
  problem_.t_min_s = nullptr;
  problem_.t_min_count = 0;
  const int n_min = p.t_min_count > 0 && p.t_min_s != nullptr ? (p.t_min_count < kMaxSteps + 1 ? p.t_min_count : kMaxSteps + 1) : 0;
  for (int k = 0; k < n_min; ++k) t_min_[u(k)] = k == 0 ? -kInf : p.t_min_s[u(k)];
  if (!grid_.build(problem_, t_min_.data(), 0) || !table_.layout(problem_, grid_.nv, grid_.dv)) return result_;
  grid_.t_min_count = n_min < grid_.steps + 1 ? n_min : grid_.steps + 1;
  for (int i = 0; i < grid_.nv; ++i) table_.fill_row(problem_, i);
  result_.valid = true;
  result_.fixed_cost = fixed_plan_cost(problem_);
  have_hint_ = hint_nu != nullptr && hint_arrival != nullptr;
  for (int l = 0; l < grid_.light_count; ++l) {
    hint_[u(l)] = have_hint_ ? hint_nu[l] : 0.0;
    hint_arrival_[u(l)] = have_hint_ ? hint_arrival[l] : 0.0;
  }

  // The root's reachable range: the exact earliest arrival at every light over all grid paths
  // (only minima are taken, so E is exact), a superset of the latest; none: t_max cannot be met.
  if (!narrow(0)) {
    result_.bound = kInf;
    return result_;
  }
  const double stop_at = incumbent * (1.0 + 1e-12) + 1e-12;
  const int lights = grid_.light_count;
  std::array<Multipliers, kMaxLights + 1> nu{};  // per depth
  for (auto& row : nu) row.fill(0.0);
  // The root: no window fixed, only t_max priced. Its value bounds every plan, and a node's
  // plans are a subset of its parent's, so each node's bound is at least its parent's.
  std::array<double, kMaxLights + 1> parent{};
  parent[0] = maximise(nu[0], 0, kInf);
  result_.nodes = 1;
  if (lights == 0) {
    result_.bound = parent[0];
    return result_;
  }
  std::array<int, kMaxLights> index{};
  double frontier = kInf;
  int depth = 0;
  index[0] = 0;
  while (depth >= 0) {
    ArrivalWindow w;
    const ReachResult& range = range_[u(depth)];
    if (!window(depth, index[u(depth)], range.earliest[u(depth)], range.latest[u(depth)], w)) {
      // No further window of this light: back to the parent's next window.
      --depth;
      continue;
    }
    ++index[u(depth)];
    fixed_[u(depth + 1)] = fixed_[u(depth)];
    fixed_[u(depth + 1)][u(depth)] = w;
    if (!(w.a < w.b) || !narrow(depth + 1)) {
      ++result_.empty;
      continue;
    }
    nu[u(depth + 1)] = nu[u(depth)];
    Multipliers& x = nu[u(depth + 1)];
    // Warm start: the planner's multiplier if its arrival window is this one, else 0.
    x[u(depth)] = 0.0;
    const double t_hint = hint_arrival_[u(depth)];
    if (have_hint_ && t_hint >= w.a && t_hint < w.b) x[u(depth)] = hint_[u(depth)];
    const double ascent = maximise(x, depth + 1, stop_at);
    const double value = ascent > parent[u(depth)] ? ascent : parent[u(depth)];
    ++result_.nodes;
    if (value >= stop_at || depth + 1 == lights) {
      if (value < frontier) {
        frontier = value;
        result_.weakest_depth = depth + 1;
        for (int l = 0; l <= depth; ++l) result_.weakest[u(l)] = fixed_[u(depth + 1)][u(l)];
      }
      continue;
    }
    ++depth;
    parent[u(depth)] = value;
    index[u(depth)] = 0;
  }
  result_.bound = frontier;
  return result_;
}

}  // namespace gw::fw


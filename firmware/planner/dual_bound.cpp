#include "firmware/planner/dual_bound.hpp"

#include <cmath>
#include <limits>

#include "firmware/planner/step_cost.hpp"

namespace gw::fw {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kEnd = kMaxLights;  // index of the t_max multiplier
constexpr int kLineIterations = 14;
constexpr int kSweeps = 3;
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

bool DualBound::window(int light, int index, Window& w) const {
  const gw::model::SignalTiming& s = grid_.light(light);
  const double t_min = grid_.t_min_at(grid_.light_point[u(light)]);
  const double lo = earliest_[u(light)] > t_min ? earliest_[u(light)] : t_min;
  const double cycle = s.cycle_s();
  // First window that ends after lo, then the index-th after it.
  const double n0 = std::floor((lo - s.offset_s) / cycle);
  const double g0 = s.offset_s + (n0 + index) * cycle;
  const double g1 = g0 + s.green_s;
  if (g0 > latest_[u(light)]) return false;
  w.a = g0 > lo ? g0 : lo;  // every path arrives at or after `lo`
  w.b = g1;
  return true;
}

double DualBound::evaluate(const Multipliers& nu, int fixed, PassOutcome& o) {
  PassPrices prices;
  prices.cost_weight = 1.0;
  double sum = nu[u(kEnd)];
  for (int s = grid_.light_count; s >= 0; --s) {
    if (s < grid_.light_count && s < fixed) sum += nu[u(s)];
    prices.segment[u(s)] = sum;
  }
  pass_.begin(grid_, table_, prices, nullptr);
  for (int k = 0; k < grid_.steps; ++k) pass_.stage(k);
  o = pass_.finish();
  ++result_.passes;
  if (!o.found) return kInf;
  const double t0 = problem_.t0_s;
  double value = o.score + nu[u(kEnd)] * (t0 - problem_.t_max_s);
  for (int l = 0; l < fixed; ++l) {
    const double n = nu[u(l)];
    const double h = n > 0.0 ? n * fixed_[u(l)].b : n * fixed_[u(l)].a;
    value += n * t0 - h;
  }
  return value;
}

// One-sided derivative of L at ν along d, from the pass outcome at ν: Σ_c d_c·∂L/∂ν_c, where
// at a kink of h_ℓ (ν_ℓ = 0) the side that d moves into is taken.
double DualBound::slope(const Multipliers& nu, const Multipliers& d, int fixed, const PassOutcome& o) const {
  double sum = 0.0;
  for (int c = 0; c < fixed; ++c) {
    if (d[u(c)] == 0.0) continue;
    const double t = o.light_time[u(c)];
    const Window& w = fixed_[u(c)];
    const bool upper = nu[u(c)] > 0.0 || (nu[u(c)] == 0.0 && d[u(c)] > 0.0);
    sum += d[u(c)] * (upper ? t - w.b : t - w.a);
  }
  if (d[u(kEnd)] != 0.0) sum += d[u(kEnd)] * (o.end_time_s - problem_.t_max_s);
  return sum;
}

// Maximises the concave piecewise-linear L along ν + s·d, s ≥ 0 (s ≤ s_max keeps ν_end ≥ 0):
// bracket by doubling steps, then tangent intersections of the bracket ends. Keeps the best
// point in nu / best / best_o; returns whether it moved.
bool DualBound::line_search(Multipliers& nu, const Multipliers& d, int fixed, double stop_at, double& best,
                            PassOutcome& best_o) {
  const double g0 = slope(nu, d, fixed, best_o);
  if (!(g0 > 0.0)) return false;
  double s_max = kInf;
  if (d[u(kEnd)] < 0.0) s_max = nu[u(kEnd)] / -d[u(kEnd)];
  if (!(s_max > 0.0)) return false;
  double scale = 0.0;
  for (int c = 0; c <= kEnd; ++c) scale = std::fmax(scale, std::fabs(nu[u(c)]));
  double norm = 0.0;
  for (int c = 0; c <= kEnd; ++c) norm = std::fmax(norm, std::fabs(d[u(c)]));
  PassOutcome o;
  Multipliers trial{};
  const Multipliers origin = nu;
  bool moved = false;
  auto take = [&](double val) {
    if (val > best) {
      best = val;
      best_o = o;
      nu = trial;
      moved = true;
    }
  };
  // Bracket: `lo` keeps the ascent side (positive slope), `hi` the far side.
  double lo_s = 0.0;
  double lo_val = best;
  double lo_g = g0;
  double hi_s = 0.0;
  double hi_val = 0.0;
  double hi_g = 0.0;
  bool bracketed = false;
  double step = 0.05 * (1.0 + scale) / norm;
  for (int it = 0; it < 40 && !bracketed && best < stop_at; ++it) {
    double s = lo_s + step;
    const bool clipped = s >= s_max;
    if (clipped) s = s_max;
    for (int c = 0; c <= kEnd; ++c) trial[u(c)] = origin[u(c)] + s * d[u(c)];
    if (trial[u(kEnd)] < 0.0) trial[u(kEnd)] = 0.0;
    const double val = evaluate(trial, fixed, o);
    const double g = slope(trial, d, fixed, o);
    take(val);
    if (!std::isfinite(val)) break;
    if (g > 0.0 && !clipped) {
      lo_s = s;
      lo_val = val;
      lo_g = g;
      step *= 2.0;
    } else {
      if (g > 0.0) return moved;  // the slope is still positive at the ν_end = 0 limit
      hi_s = s;
      hi_val = val;
      hi_g = g;
      bracketed = true;
    }
  }
  for (int it = 0; bracketed && it < kLineIterations && best < stop_at; ++it) {
    // Tangent lines at the bracket ends meet above the maximum of the concave L.
    double s = 0.5 * (lo_s + hi_s);
    if (lo_g != hi_g) {
      const double cross = (hi_val - lo_val + lo_g * lo_s - hi_g * hi_s) / (lo_g - hi_g);
      const double top = lo_val + lo_g * (cross - lo_s);
      if (top - best <= 1e-9 * (1.0 + std::fabs(best))) break;
      if (cross > lo_s && cross < hi_s) s = cross;
    }
    for (int c = 0; c <= kEnd; ++c) trial[u(c)] = origin[u(c)] + s * d[u(c)];
    if (trial[u(kEnd)] < 0.0) trial[u(kEnd)] = 0.0;
    const double val = evaluate(trial, fixed, o);
    const double g = slope(trial, d, fixed, o);
    take(val);
    if (g > 0.0) {
      lo_s = s;
      lo_val = val;
      lo_g = g;
    } else {
      hi_s = s;
      hi_val = val;
      hi_g = g;
    }
    if (g == 0.0) break;
  }
  return moved;
}

// Ascent over a fixed set of directions per sweep: each multiplier ν_c alone, each segment
// price λ_s alone (ν_s up and ν_s−1 down by the same amount: coupled lights move together),
// and the subgradient. L is concave but not smooth, so a search along the coordinates alone
// can stop at a kink that another direction still climbs.
double DualBound::maximise(Multipliers& nu, int fixed, double stop_at) {
  PassOutcome o;
  double best = evaluate(nu, fixed, o);
  PassOutcome best_o = o;
  for (int sweep = 0; sweep < kSweeps && best < stop_at; ++sweep) {
    bool moved = false;
    auto along = [&](const Multipliers& d) {
      if (best >= stop_at) return;
      Multipliers neg{};
      for (int c = 0; c <= kEnd; ++c) neg[u(c)] = -d[u(c)];
      if (line_search(nu, d, fixed, stop_at, best, best_o)) moved = true;
      else if (line_search(nu, neg, fixed, stop_at, best, best_o)) moved = true;
    };
    Multipliers d{};
    for (int c = 0; c <= fixed; ++c) {
      d.fill(0.0);
      d[u(c == fixed ? kEnd : c)] = 1.0;
      along(d);
    }
    for (int s = 1; s <= fixed; ++s) {
      d.fill(0.0);
      d[u(s == fixed ? kEnd : s)] = 1.0;
      d[u(s - 1)] = -1.0;
      along(d);
    }
    // The subgradient: ascent direction of every term at once (ν_end held at 0 if it would go below).
    d.fill(0.0);
    Multipliers unit{};
    for (int c = 0; c <= fixed; ++c) {
      const int i = c == fixed ? kEnd : c;
      unit.fill(0.0);
      unit[u(i)] = 1.0;
      const double up = slope(nu, unit, fixed, best_o);
      unit[u(i)] = -1.0;
      const double down = slope(nu, unit, fixed, best_o);
      d[u(i)] = up > 0.0 ? up : (down > 0.0 ? -down : 0.0);
    }
    if (d[u(kEnd)] < 0.0 && nu[u(kEnd)] <= 0.0) d[u(kEnd)] = 0.0;
    if (line_search(nu, d, fixed, stop_at, best, best_o)) moved = true;
    if (!moved) break;
  }
  return best;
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

  // Exact earliest arrival at every light over all grid paths: a minimum-time pass.
  {
    PassPrices time_only;
    time_only.cost_weight = 0.0;
    time_only.segment.fill(1.0);
    pass_.begin(grid_, table_, time_only, nullptr);
    for (int k = 0; k < grid_.steps; ++k) pass_.stage(k);
    const PassOutcome o = pass_.finish();
    ++result_.passes;
    if (!o.found || o.score + problem_.t0_s > problem_.t_max_s) {
      result_.bound = kInf;  // the route end cannot be reached by t_max at all
      return result_;
    }
    for (int l = 0; l < grid_.light_count; ++l) {
      earliest_[u(l)] = o.light_row_min[u(l)];
      latest_[u(l)] = grid_.t_limit_at(grid_.light_point[u(l)]);
    }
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
    Window w;
    if (!window(depth, index[u(depth)], w)) {
      // No further window of this light: back to the parent's next window.
      --depth;
      if (depth >= 0) ++index[u(depth)];
      continue;
    }
    fixed_[u(depth)] = w;
    nu[u(depth + 1)] = nu[u(depth)];
    Multipliers& x = nu[u(depth + 1)];
    // Warm start: the planner's multiplier if its arrival window is this one, else 0.
    x[u(depth)] = 0.0;
    const double t_hint = hint_arrival_[u(depth)];
    if (have_hint_ && t_hint >= w.a && t_hint < w.b) x[u(depth)] = hint_[u(depth)];
    if (!(w.a < w.b)) {
      ++index[u(depth)];
      continue;
    }
    const double ascent = maximise(x, depth + 1, stop_at);
    const double value = ascent > parent[u(depth)] ? ascent : parent[u(depth)];
    ++result_.nodes;
    if (value >= stop_at || depth + 1 == lights) {
      if (value < frontier) frontier = value;
      ++index[u(depth)];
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

#include "tests/planner/reference_dp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "tests/planner/legacy/legacy_class_speeds.hpp"
#include "firmware/planner/step_cost.hpp"

namespace gw::fw::reference {

using legacy::class_target_speeds;
using legacy::kTimeClasses;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Grid {
  int steps = 0;
  int nv = 0;
  double dv = 0.0;
  double v_top = 0.0;
  std::vector<int> j_max;          // per point
  std::vector<int> light_of_point; // per point, −1 if none
};

Grid make_grid(const PlanningProblem& p) {
  Grid g;
  g.steps = static_cast<int>(std::ceil((p.route_length_m - p.s0_m) / p.ds_m - 1e-9));
  double v_cap = p.speed_limit_mps;
  for (int z = 0; z < p.zone_count; ++z) v_cap = std::fmax(v_cap, p.zones[static_cast<unsigned>(z)].limit_mps);
  g.dv = p.velocity_step_mps;
  g.nv = static_cast<int>(std::floor(v_cap / g.dv + 1e-9)) + 1;
  g.v_top = (g.nv - 1) * g.dv;
  g.j_max.resize(static_cast<std::size_t>(g.steps + 1));
  g.light_of_point.assign(static_cast<std::size_t>(g.steps + 1), -1);
  for (int k = 0; k <= g.steps; ++k) {
    const int idx = static_cast<int>(std::floor(p.speed_limit_at(p.s0_m + k * p.ds_m) / g.dv + 1e-9));
    g.j_max[static_cast<std::size_t>(k)] = idx > g.nv - 1 ? g.nv - 1 : idx;
  }
  for (int l = 0; l < static_cast<int>(p.lights.size()); ++l) {
    const double point = std::round((p.lights[static_cast<unsigned>(l)].position_m - p.s0_m) / p.ds_m);
    if (point >= 1.0 && point <= g.steps && g.light_of_point[static_cast<std::size_t>(point)] < 0) {
      g.light_of_point[static_cast<std::size_t>(point)] = l;
    }
  }
  return g;
}

double penalty_at(const PlanningProblem& p, const Grid& g, int point, double t) {
  const int l = g.light_of_point[static_cast<std::size_t>(point)];
  return (l >= 0 && !p.lights[static_cast<unsigned>(l)].is_green(t)) ? p.weights.red_penalty : 0.0;
}

double t_limit(const PlanningProblem& p, const Grid& g, int point) {
  return p.t_max_s - (g.steps - point) * p.ds_m / g.v_top;
}

// Per-point minimum arrival time (PlanningProblem::t_min_s); entry 0 is ignored.
double t_min_at(const PlanningProblem& p, int point) {
  return point >= 1 && point < p.t_min_count ? p.t_min_s[static_cast<std::size_t>(point)] : -kInf;
}
}  // namespace

// The same class time prices as DpPlanner::compute_prices (see dp_planner.hpp).
std::vector<double> class_prices(const PlanningProblem& p, const Grid& g) {
  std::vector<double> lambda(kTimeClasses, 0.0);
  if (g.nv < 4) return lambda;
  auto cruise = [&](int j) {
    const StepTerms s = step_terms(p, j * g.dv, j * g.dv);
    return s.valid ? weighted_cost(p.weights, s) : kInf;
  };
  int best = 1;
  for (int j = 2; j < g.nv; ++j)
    if (cruise(j) < cruise(best)) best = j;
  const auto speeds = class_target_speeds(p, best * g.dv, g.v_top);
  for (int c = 1; c < kTimeClasses; ++c) {
    const double target = std::round(speeds[static_cast<std::size_t>(c)] / g.dv);
    const int jt = target < 2.0 ? 2 : (target > g.nv - 2 ? g.nv - 2 : static_cast<int>(target));
    const double l = (cruise(jt + 1) - cruise(jt - 1)) / (p.ds_m / ((jt - 1) * g.dv) - p.ds_m / ((jt + 1) * g.dv));
    lambda[static_cast<std::size_t>(c)] = std::isfinite(l) ? l : 0.0;
  }
  return lambda;
}

ReferenceResult textbook_dp(const PlanningProblem& p) {
  const Grid g = make_grid(p);
  const int classes = kTimeClasses;
  const std::vector<double> lambda = class_prices(p, g);
  // State (class c, speed j) at index c·nv + j; every class starts with the same paths.
  const auto states = static_cast<std::size_t>(g.nv * classes);
  std::vector<double> cost(states, kInf), time(states, 0.0);
  ReferenceResult r;
  for (int j = 0; j <= g.j_max[1]; ++j) {
    const StepTerms s = step_terms(p, p.v0_mps, j * g.dv);
    ++r.transitions;
    if (!s.valid) continue;
    const double t = p.t0_s + s.dt_s;
    if (t > t_limit(p, g, 1) || t < t_min_at(p, 1)) continue;
    const double c = weighted_cost(p.weights, s) + penalty_at(p, g, 1, t);
    for (int b = 0; b < classes; ++b) {
      cost[static_cast<std::size_t>(b * g.nv + j)] = c;
      time[static_cast<std::size_t>(b * g.nv + j)] = t;
    }
  }
  for (int k = 1; k < g.steps; ++k) {
    std::vector<double> next_cost(states, kInf), next_time(states, 0.0), next_score(states, kInf);
    const bool light = g.light_of_point[static_cast<std::size_t>(k + 1)] >= 0;
    for (int b = 0; b < classes; ++b) {
      for (int i = 0; i <= g.j_max[static_cast<std::size_t>(k)]; ++i) {
        const auto from = static_cast<std::size_t>(b * g.nv + i);
        if (cost[from] == kInf) continue;
        for (int j = 0; j <= g.j_max[static_cast<std::size_t>(k + 1)]; ++j) {
          if (std::abs(j - i) > kMaxSpeedOffset) continue;
          const StepTerms s = step_terms(p, i * g.dv, j * g.dv);
          if (!s.valid) continue;
          ++r.transitions;
          const double t = time[from] + s.dt_s;
          if (t > t_limit(p, g, k + 1) || t < t_min_at(p, k + 1)) continue;
          const double c = cost[from] + weighted_cost(p.weights, s) + penalty_at(p, g, k + 1, t);
          // A path keeps its class (time price) except at a light's point.
          for (int b2 = light ? 0 : b; b2 <= (light ? classes - 1 : b); ++b2) {
            const auto to = static_cast<std::size_t>(b2 * g.nv + j);
            const double score = c + lambda[static_cast<std::size_t>(b2)] * t;
            if (score < next_score[to]) {
              next_score[to] = score;
              next_cost[to] = c;
              next_time[to] = t;
            }
          }
        }
      }
    }
    cost.swap(next_cost);
    time.swap(next_time);
  }
  r.cost = kInf;
  for (std::size_t s = 0; s < states; ++s) {
    if (cost[s] < r.cost) {
      r.cost = cost[s];
      r.end_time_s = time[s];
    }
  }
  r.feasible = r.cost < kInf;
  return r;
}

ReferenceResult exact_vt_dp(const PlanningProblem& p, double time_bin_s) {
  const Grid g = make_grid(p);
  const int bins = static_cast<int>(std::ceil((p.t_max_s - p.t0_s) / time_bin_s)) + 1;
  const auto states = static_cast<std::size_t>(g.nv) * static_cast<std::size_t>(bins);
  std::vector<double> cost(states, kInf), time(states, 0.0), next_cost(states, kInf), next_time(states, 0.0);
  std::vector<std::size_t> active, next_active;
  ReferenceResult r;
  auto bin_of = [&](double t) { return static_cast<std::size_t>((t - p.t0_s) / time_bin_s); };
  auto relax = [&](std::vector<double>& c_row, std::vector<double>& t_row, std::vector<std::size_t>& list, int j,
                   double t, double c) {
    const std::size_t idx = static_cast<std::size_t>(j) * static_cast<std::size_t>(bins) + bin_of(t);
    if (c_row[idx] == kInf) list.push_back(idx);
    if (c < c_row[idx]) {
      c_row[idx] = c;
      t_row[idx] = t;
    }
  };
  for (int j = 0; j <= g.j_max[1]; ++j) {
    const StepTerms s = step_terms(p, p.v0_mps, j * g.dv);
    ++r.transitions;
    if (!s.valid) continue;
    const double t = p.t0_s + s.dt_s;
    if (t > t_limit(p, g, 1) || t < t_min_at(p, 1)) continue;
    relax(cost, time, active, j, t, weighted_cost(p.weights, s) + penalty_at(p, g, 1, t));
  }
  // Step costs do not depend on time: tabulate them once (this is a reference for the
  // optimum, not for speed).
  std::vector<StepTerms> table(static_cast<std::size_t>(g.nv * g.nv));
  for (int i = 0; i < g.nv; ++i)
    for (int j = 0; j < g.nv; ++j) table[static_cast<std::size_t>(i * g.nv + j)] = step_terms(p, i * g.dv, j * g.dv);
  for (int k = 1; k < g.steps; ++k) {
    next_active.clear();
    const int jm = g.j_max[static_cast<std::size_t>(k + 1)];
    const double limit = t_limit(p, g, k + 1);
    const double t_min = t_min_at(p, k + 1);
    for (const std::size_t from : active) {
      const int i = static_cast<int>(from / static_cast<std::size_t>(bins));
      if (i > g.j_max[static_cast<std::size_t>(k)]) continue;
      for (int j = std::max(0, i - kMaxSpeedOffset); j <= std::min(jm, i + kMaxSpeedOffset); ++j) {
        const StepTerms& s = table[static_cast<std::size_t>(i * g.nv + j)];
        if (!s.valid) continue;
        ++r.transitions;
        const double t = time[from] + s.dt_s;
        if (t > limit || t < t_min) continue;
        relax(next_cost, next_time, next_active, j, t,
              cost[from] + weighted_cost(p.weights, s) + penalty_at(p, g, k + 1, t));
      }
    }
    for (const std::size_t idx : active) cost[idx] = kInf;
    cost.swap(next_cost);
    time.swap(next_time);
    active.swap(next_active);
  }
  r.cost = kInf;
  for (const std::size_t idx : active) {
    if (cost[idx] < r.cost) {
      r.cost = cost[idx];
      r.end_time_s = time[idx];
    }
  }
  r.feasible = r.cost < kInf;
  return r;
}

GreenVtResult green_vt_dp(const PlanningProblem& p, double time_bin_s, double upper_bound) {
  const Grid g = make_grid(p);
  GreenVtResult r;
  std::vector<StepTerms> table(static_cast<std::size_t>(g.nv * g.nv));
  for (int i = 0; i < g.nv; ++i)
    for (int j = 0; j < g.nv; ++j) table[static_cast<std::size_t>(i * g.nv + j)] = step_terms(p, i * g.dv, j * g.dv);
  // Cost-to-go without time constraints: h[k][j] ≤ the cost of every completion from (k, j).
  std::vector<std::vector<double>> h(static_cast<std::size_t>(g.steps + 1), std::vector<double>(static_cast<std::size_t>(g.nv), kInf));
  for (int j = 0; j <= g.j_max[static_cast<std::size_t>(g.steps)]; ++j) h[static_cast<std::size_t>(g.steps)][static_cast<std::size_t>(j)] = 0.0;
  for (int k = g.steps - 1; k >= 1; --k) {
    for (int i = 0; i <= g.j_max[static_cast<std::size_t>(k)]; ++i) {
      double best = kInf;
      for (int j = std::max(0, i - kMaxSpeedOffset); j <= std::min(g.j_max[static_cast<std::size_t>(k + 1)], i + kMaxSpeedOffset); ++j) {
        const StepTerms& s = table[static_cast<std::size_t>(i * g.nv + j)];
        if (s.valid) best = std::fmin(best, weighted_cost(p.weights, s) + h[static_cast<std::size_t>(k + 1)][static_cast<std::size_t>(j)]);
      }
      h[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] = best;
    }
  }
  const double cut = upper_bound + 1e-9 * (1.0 + std::fabs(upper_bound));
  auto window_ok = [&](int point, double t) {
    const int l = g.light_of_point[static_cast<std::size_t>(point)];
    return t <= t_limit(p, g, point) && t >= t_min_at(p, point) && (l < 0 || p.lights[static_cast<unsigned>(l)].is_green(t));
  };
  const int bins = static_cast<int>(std::ceil((p.t_max_s - p.t0_s) / time_bin_s)) + 1;
  const auto states = static_cast<std::size_t>(g.nv) * static_cast<std::size_t>(bins);
  std::vector<double> cost(states, kInf), time(states, 0.0), next_cost(states, kInf), next_time(states, 0.0);
  std::vector<std::size_t> active, next_active;
  auto relax = [&](std::vector<double>& c_row, std::vector<double>& t_row, std::vector<std::size_t>& list, int j, double t, double c) {
    const std::size_t idx = static_cast<std::size_t>(j) * static_cast<std::size_t>(bins) + static_cast<std::size_t>((t - p.t0_s) / time_bin_s);
    if (c_row[idx] == kInf) list.push_back(idx);
    if (c < c_row[idx]) {
      c_row[idx] = c;
      t_row[idx] = t;
    }
  };
  for (int j = 0; j <= g.j_max[1]; ++j) {
    const StepTerms s = step_terms(p, p.v0_mps, j * g.dv);
    ++r.transitions;
    if (!s.valid) continue;
    const double t = p.t0_s + s.dt_s;
    const double c = weighted_cost(p.weights, s);
    if (!window_ok(1, t) || c + h[1][static_cast<std::size_t>(j)] > cut) continue;
    relax(cost, time, active, j, t, c);
  }
  r.labels = active.size();
  r.peak_labels = active.size();
  for (int k = 1; k < g.steps; ++k) {
    next_active.clear();
    const int jm = g.j_max[static_cast<std::size_t>(k + 1)];
    const std::vector<double>& h_next = h[static_cast<std::size_t>(k + 1)];
    for (const std::size_t from : active) {
      const int i = static_cast<int>(from / static_cast<std::size_t>(bins));
      for (int j = std::max(0, i - kMaxSpeedOffset); j <= std::min(jm, i + kMaxSpeedOffset); ++j) {
        const StepTerms& s = table[static_cast<std::size_t>(i * g.nv + j)];
        if (!s.valid) continue;
        ++r.transitions;
        const double c = cost[from] + weighted_cost(p.weights, s);
        if (c + h_next[static_cast<std::size_t>(j)] > cut) continue;
        const double t = time[from] + s.dt_s;
        if (!window_ok(k + 1, t)) continue;
        relax(next_cost, next_time, next_active, j, t, c);
      }
    }
    for (const std::size_t idx : active) cost[idx] = kInf;
    cost.swap(next_cost);
    time.swap(next_time);
    active.swap(next_active);
    r.labels += active.size();
    r.peak_labels = std::max<unsigned long long>(r.peak_labels, active.size());
  }
  r.cost = kInf;
  for (const std::size_t idx : active) {
    if (cost[idx] < r.cost) {
      r.cost = cost[idx];
      r.end_time_s = time[idx];
    }
  }
  r.feasible = r.cost < kInf;
  return r;
}

ReferenceResult brute_force(const PlanningProblem& p) {
  const Grid g = make_grid(p);
  ReferenceResult r;
  r.cost = kInf;
  std::vector<int> seq(static_cast<std::size_t>(g.steps + 1), 0);  // seq[k]: speed index at point k ≥ 1
  for (;;) {
    double c = 0.0;
    double t = p.t0_s;
    double v = p.v0_mps;
    bool ok = true;
    for (int k = 1; k <= g.steps && ok; ++k) {
      const int j = seq[static_cast<std::size_t>(k)];
      if (j > g.j_max[static_cast<std::size_t>(k)]) {
        ok = false;
        break;
      }
      const StepTerms s = step_terms(p, v, j * g.dv);
      ++r.transitions;
      if (!s.valid) {
        ok = false;
        break;
      }
      t += s.dt_s;
      if (t < t_min_at(p, k)) {
        ok = false;
        break;
      }
      c += weighted_cost(p.weights, s) + penalty_at(p, g, k, t);
      v = j * g.dv;
    }
    if (ok && t <= p.t_max_s && c < r.cost) {
      r.cost = c;
      r.end_time_s = t;
    }
    int k = 1;  // odometer increment
    while (k <= g.steps && ++seq[static_cast<std::size_t>(k)] == g.nv) seq[static_cast<std::size_t>(k++)] = 0;
    if (k > g.steps) break;
  }
  r.feasible = r.cost < kInf;
  return r;
}

ReferenceResult brute_force_green(const PlanningProblem& p) {
  const Grid g = make_grid(p);
  ReferenceResult r;
  r.cost = kInf;
  std::vector<int> seq(static_cast<std::size_t>(g.steps + 1), 0);  // seq[k]: speed index at point k ≥ 1
  for (;;) {
    double c = 0.0;
    double t = p.t0_s;
    double v = p.v0_mps;
    bool ok = true;
    for (int k = 1; k <= g.steps && ok; ++k) {
      const int j = seq[static_cast<std::size_t>(k)];
      if (j > g.j_max[static_cast<std::size_t>(k)]) {
        ok = false;
        break;
      }
      const StepTerms s = step_terms(p, v, j * g.dv);
      ++r.transitions;
      if (!s.valid) {
        ok = false;
        break;
      }
      t += s.dt_s;
      if (t < t_min_at(p, k)) {
        ok = false;
        break;
      }
      if (penalty_at(p, g, k, t) > 0.0) {
        ok = false;  // a light reached in red: not a feasible plan
        break;
      }
      c += weighted_cost(p.weights, s);
      v = j * g.dv;
    }
    if (ok && t <= p.t_max_s && c < r.cost) {
      r.cost = c;
      r.end_time_s = t;
    }
    int k = 1;  // odometer increment
    while (k <= g.steps && ++seq[static_cast<std::size_t>(k)] == g.nv) seq[static_cast<std::size_t>(k++)] = 0;
    if (k > g.steps) break;
  }
  r.feasible = r.cost < kInf;
  return r;
}


}  // namespace gw::fw::reference

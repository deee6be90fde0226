#include "firmware/planner/window_reachability.hpp"

#include <limits>

#include "firmware/planner/step_cost.hpp"

namespace gw::fw {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kV = kMaxVelocityPoints;
unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

void narrow_to_reach(const ReachResult& r, ArrivalWindow* w, int n) {
  for (int l = 0; l < n; ++l) {
    if (r.earliest[u(l)] > w[l].a) w[l].a = r.earliest[u(l)];
    if (r.latest[u(l)] < w[l].b) w[l].b = r.latest[u(l)];
  }
}

void WindowReachability::begin(const RouteGrid& grid, const TransitionTable& table, const ArrivalWindow* windows,
                               int fixed) {
  grid_ = &grid;
  table_ = &table;
  fixed_ = fixed < grid.light_count ? fixed : grid.light_count;
  for (int l = 0; l < fixed_; ++l) windows_[u(l)] = windows[l];
  dead_ = false;
  result_ = ReachResult{};
  result_.earliest.fill(kInf);
  result_.latest.fill(-kInf);
}

// Cuts the intervals of row `row` (point `point`) by the constraints there; records a light's
// range and whether any state is live.
void WindowReachability::cut(int point, int row) {
  const RouteGrid& g = *grid_;
  double a = -kInf;
  double b = g.t_limit_at(point);
  const int light = g.light_at(point);
  if (light >= 0) {
    const double t_min = g.t_min_at(point);
    a = t_min > a ? t_min : a;
    if (light < fixed_) {
      const ArrivalWindow& w = windows_[u(light)];
      a = w.a > a ? w.a : a;
      b = w.b < b ? w.b : b;
    }
  }
  double* lo = lo_[u(row)].data();
  double* hi = hi_[u(row)].data();
  bool live = false;
  double first = kInf;
  double last = -kInf;
  for (int j = 0; j < g.nv; ++j) {
    const double x = lo[j] > a ? lo[j] : a;
    const double y = hi[j] < b ? hi[j] : b;
    // [x, y] holds every reachable time in [a, b]; at a window's end (b exclusive) x = b is empty.
    const bool empty = x > y || (light >= 0 && light < fixed_ && x >= b);
    if (empty) {
      lo[j] = kInf;
      hi[j] = -kInf;
      continue;
    }
    lo[j] = x;
    hi[j] = y;
    live = true;
    first = x < first ? x : first;
    last = y > last ? y : last;
  }
  if (!live) dead_ = true;
  if (light >= 0 && live) {
    result_.earliest[u(light)] = first;
    result_.latest[u(light)] = last;
  }
}

void WindowReachability::stage(int k) {
  const RouteGrid& g = *grid_;
  const int nxt = (k + 1) & 1;
  double* nlo = lo_[u(nxt)].data();
  double* nhi = hi_[u(nxt)].data();
  for (int j = 0; j < kV; ++j) {
    nlo[j] = kInf;
    nhi[j] = -kInf;
  }
  if (dead_) return;
  const int j_max = g.speed_limit_index(k + 1);
  if (k == 0) {
    // The first step leaves the exact (possibly off-grid) start speed v0.
    const PlanningProblem& p = *g.problem;
    for (int j = 0; j <= j_max; ++j) {
      const StepTerms s = step_terms(p, p.v0_mps, j * g.dv);
      if (!s.valid) continue;
      nlo[j] = p.t0_s + s.dt_s;
      nhi[j] = p.t0_s + s.dt_s;
    }
  } else {
    const TransitionTable& tab = *table_;
    const double* lo = lo_[u(k & 1)].data();
    const double* hi = hi_[u(k & 1)].data();
    const int i_max = g.speed_limit_index(k);
    const double* dts = tab.dt();
    for (int slot = 0; slot < kFanWidth; ++slot) {
      const int off = slot - kMaxSpeedOffset;
      const int a = tab.lo(slot);
      int z = tab.hi(slot) < i_max ? tab.hi(slot) : i_max;
      z = z < j_max - off ? z : j_max - off;
      if (a > z) continue;
      const int e = tab.entry(slot, a);
      for (int m = 0; m <= z - a; ++m) {
        const int i = a + m;
        const double dt = dts[e + m];
        const double x = lo[i] + dt;  // +inf for a dead source
        const double y = hi[i] + dt;  // −inf for a dead source
        nlo[i + off] = x < nlo[i + off] ? x : nlo[i + off];
        nhi[i + off] = y > nhi[i + off] ? y : nhi[i + off];
      }
    }
  }
  cut(k + 1, nxt);
}

const ReachResult& WindowReachability::finish() {
  result_.feasible = !dead_;
  if (dead_) {
    result_.earliest.fill(kInf);
    result_.latest.fill(-kInf);
  }
  return result_;
}

const ReachResult& WindowReachability::run(const RouteGrid& grid, const TransitionTable& table,
                                           const ArrivalWindow* windows, int fixed) {
  begin(grid, table, windows, fixed);
  for (int k = 0; k < grid.steps && !dead_; ++k) stage(k);
  return finish();
}

}  // namespace gw::fw

#include "firmware/planner/short_route_search.hpp"

#include <limits>

#include "firmware/planner/step_cost.hpp"

namespace gw::fw {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

void ShortRouteSearch::begin(const RouteGrid& grid, const TransitionTable& table, CostToGoTable& h, double incumbent) {
  grid_ = &grid;
  table_ = &table;
  h_ = &h;
  best_ = incumbent;
  found_ = false;
  exhaustive_ = false;
  expansions_ = 0;
  running_ = applies(grid);
  if (!running_) return;
  const int n = grid.steps;
  for (int j = 0; j < kMaxVelocityPoints; ++j) h[u(n)][u(j)] = 0.0;
  h_row_ = n - 1;
  depth_ = 0;
  next_[0] = 0;
  time_[0] = grid.problem->t0_s;
  cost_[0] = 0.0;
}

bool ShortRouteSearch::advance() {
  if (!running_) return false;
  if (h_row_ >= 1) {
    // h(k, i) = min over valid steps i → j within the limit at k + 1 of c(i, j) + h(k + 1, j).
    const RouteGrid& g = *grid_;
    const int k = h_row_--;
    const int i_max = g.speed_limit_index(k);
    const int j_max = g.speed_limit_index(k + 1);
    for (int i = 0; i < kMaxVelocityPoints; ++i) {
      double best = kInf;
      for (int j = 0; i <= i_max && j <= j_max; ++j) {
        if (!table_->valid(i, j)) continue;
        const double c = table_->cost_of(i, j) + h_at(k + 1, j);
        best = c < best ? c : best;
      }
      (*h_)[u(k)][u(i)] = best;
    }
    return true;
  }
  for (int n = 0; n < kShortRouteNodesPerUnit; ++n) {
    if (!expand()) {
      running_ = false;
      return false;
    }
  }
  return true;
}

// One expansion: the next child of the state on top of the stack, or a pop when it has none.
// False when the search is over (every sequence seen, or the budget spent).
bool ShortRouteSearch::expand() {
  const RouteGrid& g = *grid_;
  const PlanningProblem& p = *g.problem;
  if (expansions_ >= kShortRouteNodeBudget) return false;
  const int d = depth_;
  const int point = d + 1;
  const int j_max = g.speed_limit_index(point);
  const int j = next_[u(d)]++;
  if (j > j_max) {
    if (--depth_ < 0) {
      exhaustive_ = true;
      return false;
    }
    return true;
  }
  ++expansions_;
  double c = 0.0;
  double dt = 0.0;
  if (d == 0) {
    // The first step leaves the exact (possibly off-grid) start speed v0.
    const StepTerms s = step_terms(p, p.v0_mps, j * g.dv);
    if (!s.valid) return true;
    c = weighted_cost(p.weights, s);
    dt = s.dt_s;
  } else {
    const int i = speed_[u(d)];
    if (!table_->valid(i, j)) return true;
    c = table_->cost_of(i, j);
    dt = table_->dt_of(i, j);
  }
  const double t = time_[u(d)] + dt;
  const double cost = cost_[u(d)] + c;
  if (t > g.t_limit_at(point) || t < g.t_min_at(point)) return true;
  const int light = g.light_at(point);
  if (light >= 0 && !g.light(light).is_green(t)) return true;
  if (!(cost + h_at(point, j) < best_)) return true;
  speed_[u(point)] = static_cast<std::uint8_t>(j);
  if (point == g.steps) {
    best_ = cost;
    found_ = true;
    for (int k = 1; k <= g.steps; ++k) best_path_[u(k)] = speed_[u(k)];
    return true;
  }
  depth_ = point;
  next_[u(point)] = 0;
  time_[u(point)] = t;
  cost_[u(point)] = cost;
  return true;
}

}  // namespace gw::fw

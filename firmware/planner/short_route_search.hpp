// Exhaustive depth-first branch and bound over the speed sequences of a short route: the exact
// grid optimum where the Lagrangian method can miss it.
//
// The relaxation only finds paths on the lower convex hull of cost against arrival time; on a
// coarse or short grid the optimum can lie off that hull, and then the price search, the
// splice and the dual round all end above it. For a route of at most kShortRouteMaxSteps
// steps the planner closes that gap exactly: a depth-first search over v_1 … v_N (an explicit
// stack, no recursion) that prunes a partial sequence when
//   - it breaks a constraint at the point just reached: a light not in green, t < t_min,k, or
//     t > t_max less the rest of the route at top speed (the checks of a feasible plan);
//   - its cost so far plus h(k, v) reaches the best plan's cost, where h is the exact cost to
//     go without time constraints (a backward 2-D DP: a lower bound on every completion).
// Children are tried in ascending speed. A search that finishes has seen every sequence not
// pruned, so its best plan is the optimum over all feasible grid plans (equal to brute force).
// It stops after kShortRouteNodeBudget expansions; the best plan found so far is still a valid
// plan, but not proven optimal.
//
// Memory: h needs (N + 1) × nv values; it is kept in a caller's CheckpointBank score table
// (kMaxCheckpoints rows of kMaxVelocityPoints), which the planner no longer needs once its
// passes are over; the stack holds N + 1 entries.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/planner/planner_config.hpp"
#include "firmware/planner/route_grid.hpp"
#include "firmware/planner/transition_table.hpp"

namespace gw::fw {

// Longest route (in steps) the exhaustive search runs on: h fits one checkpoint bank's table.
inline constexpr int kShortRouteMaxSteps = kMaxCheckpoints - 1;
// Node expansions of one search (each one step: a table lookup and the checks).
inline constexpr std::uint32_t kShortRouteNodeBudget = 1U << 22;
// Expansions per work unit of the planner (well within one unit's CPU budget).
inline constexpr int kShortRouteNodesPerUnit = 2048;

using CostToGoTable = std::array<std::array<double, kMaxVelocityPoints>, kMaxCheckpoints>;

class ShortRouteSearch {
 public:
  static bool applies(const RouteGrid& grid) { return grid.steps <= kShortRouteMaxSteps; }
  // incumbent: the cost of a known feasible plan (+inf if none); the search looks for cheaper.
  void begin(const RouteGrid& grid, const TransitionTable& table, CostToGoTable& h, double incumbent);
  // One work unit: a row of h, or up to kShortRouteNodesPerUnit expansions. False when over.
  bool advance();
  // Whether the search saw every sequence it did not prune (then best_cost() is the optimum).
  bool exhaustive() const { return exhaustive_; }
  bool found() const { return found_; }
  double best_cost() const { return best_; }
  // The best sequence found: speed index per point 1 … N (entry 0 unused).
  const std::array<std::uint8_t, kShortRouteMaxSteps + 1>& best_path() const { return best_path_; }
  std::uint32_t expansions() const { return expansions_; }

 private:
  bool expand();
  double h_at(int point, int j) const { return (*h_)[static_cast<unsigned>(point)][static_cast<unsigned>(j)]; }

  const RouteGrid* grid_ = nullptr;
  const TransitionTable* table_ = nullptr;
  CostToGoTable* h_ = nullptr;
  int h_row_ = 0;  // next row of h to fill (from N − 1 down to 1); 0: h complete
  bool running_ = false;
  bool exhaustive_ = false;
  bool found_ = false;
  double best_ = 0.0;
  std::uint32_t expansions_ = 0;
  int depth_ = 0;  // the stack's top: the point of the last state pushed
  std::array<std::uint8_t, kShortRouteMaxSteps + 1> speed_{};  // speed index at each point
  std::array<int, kShortRouteMaxSteps + 1> next_{};            // next child speed to try
  std::array<double, kShortRouteMaxSteps + 1> time_{};
  std::array<double, kShortRouteMaxSteps + 1> cost_{};
  std::array<std::uint8_t, kShortRouteMaxSteps + 1> best_path_{};
};

}  // namespace gw::fw

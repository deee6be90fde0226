// Distance-based DP eco-driving planner (paper §3.1, eq. 6) in fixed memory, runnable in
// bounded slices beside the 10 ms control task.
//
// Method: Lagrangian relaxation of the arrival-time constraints, with the time prices adapted
// to the instance. Each forward pass is a plain 2-D Bellman DP over (point, grid speed) whose
// step score is the eq. (6) cost plus a time price per route segment (priced_pass.hpp). The
// price search (price_search.hpp) tunes one multiplier per light until the pass's optimal path
// reaches every light in green, no earlier than t_min, at the window edge the constraint binds
// (complementary slackness up to kArrivalTolerance). The plan is the cheapest pass path that
// meets every constraint. Where the arrival T(ν) jumps over the edge (only paths on the lower
// convex hull of cost against arrival time are Lagrangian minimisers), what duality leaves is
// closed by a splice of the two bracket ends: the near-miss path P (just infeasible) and the
// feasible path Q meet at some point with the same speed; P up to that point and Q after it
// (or Q then P) is a valid grid path whose arrival lies between theirs. The cheapest splice
// that meets every constraint replaces Q if it is cheaper (a local repair at the binding light).
// Without any feasible pass, one pass with the green windows as hard label checks is tried; after
// a long search (coupled lights), the same polish passes are tried beside its best path.
// Window rounds: the free search picks each light's window in route order (the nearer edge of
// the red it meets), and a later light can then force a long wait that an earlier light's next
// window would have spread over the route. After a free search that needed more than
// kPolishAfterPasses passes or found no feasible plan, the planner runs one more search
// (a round: search, polish, splice) per light and direction, with that light's window moved
// one cycle later or earlier and the lights before it held in the windows the first plan used
// (WindowAssignment); the cheapest plan of all rounds is kept.
// Dual round, last: the Lagrangian dual over the kept plan's windows is maximised from its
// multipliers (DualAscent, pure passes). A dual value within kDualRoundTolerance of the plan's
// route-dependent cost proves the plan near-optimal for its windows and ends the round; else
// one pass with the windows as hard label checks at the best multipliers is a candidate plan
// (the route-order search's multipliers can end far from the dual optimum where several
// lights bind at once), and so is a search in those windows from the dual optimum's prices.
// Then the window neighbours (one light one cycle later or earlier) are screened by interval
// reachability and a short dual ascent; the most promising gets a dual round of its own.
// Short routes, last: on a route of at most kShortRouteMaxSteps steps an exhaustive branch
// and bound over the speed sequences (ShortRouteSearch) starts from the kept plan's cost and
// replaces it by the grid optimum (or finds a plan where the passes found none).
// dual_bound.hpp computes, from the same passes without checks, a proven lower bound over every
// feasible grid plan, so each plan's optimality gap is known.
//
// Memory: no table of back-pointers for the whole route. Each pass stores its rows every
// kCheckpointStride points (CheckpointBank; the banks of the best feasible pass and of the
// near-miss are kept); the back-track recomputes one block at a time from its checkpoint, last
// block first, recording back-pointers for that block only (Hirschberg-style checkpointing:
// one extra pass of work per path recovered).
//
// Slicing: a work unit is one transition-table row, one stage of a pass or of a back-track
// block's recomputation, a price update, a block's restore or trace, the splice, or 256 points
// of the cost evaluation. A solve split into any slices does
// exactly the same arithmetic in the same order as a one-shot solve, so the results are equal
// bit for bit. kPlannerUnitsPerSlice units fit the idle time of one 10 ms period (README).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/planner/dual_ascent.hpp"
#include "firmware/planner/plan_result.hpp"
#include "firmware/planner/planning_problem.hpp"
#include "firmware/planner/price_search.hpp"
#include "firmware/planner/priced_pass.hpp"
#include "firmware/planner/route_grid.hpp"
#include "firmware/planner/short_route_search.hpp"
#include "firmware/planner/transition_table.hpp"
#include "firmware/planner/window_reachability.hpp"

namespace gw::fw {

enum class SolveState : std::uint8_t { idle = 0, running = 1, done = 2 };

class DpPlanner {
 public:
  // Validates and latches the problem (copied) and resets the solve; no work is done yet.
  void start(const PlanningProblem& problem);
  // Performs at most max_work_units units of work. kDone once result() is final.
  SolveState advance(int max_work_units);
  // start + advance to completion.
  const PlanResult& solve(const PlanningProblem& problem);

  SolveState state() const { return state_; }
  const PlanResult& result() const { return result_; }
  std::uint64_t transitions_evaluated() const { return transitions_; }
  int step_count() const { return grid_.steps; }
  int velocity_points() const { return grid_.nv; }
  int passes() const { return passes_; }
  // Whether the last solve spliced its plan from the two bracket ends.
  bool spliced() const { return splice_used_; }
  // The multipliers of the plan's pass (per light, position order), for the bound's warm start.
  const std::array<double, kMaxLights>& multipliers() const { return kept_multipliers_; }
  // Window rounds run after the free search (0 if it was not needed).
  int rounds() const { return round_; }
  // Whether the exhaustive short-route search ran to the end: the plan (or the absence of
  // one) is then the exact optimum over every feasible grid plan.
  bool exhaustive() const { return exhaustive_; }
  const RouteGrid& grid() const { return grid_; }
  // The plan's arrival time at each light on the route (position order), the bound's warm start.
  std::array<double, kMaxLights> light_arrivals() const {
    std::array<double, kMaxLights> a{};
    for (int o = 0; o < grid_.light_count; ++o) {
      a[static_cast<unsigned>(o)] = result_.t_s[static_cast<unsigned>(grid_.light_point[static_cast<unsigned>(o)])];
    }
    return a;
  }

 private:
  enum class Phase : std::uint8_t { table, pass, update, backtrack, splice, reach, short_route, evaluate, done };
  // Why the current pass runs.
  enum class PassKind : std::uint8_t { search, hard_windows, polish, ascent, dual_primal, screen };

  bool latch_t_min(const PlanningProblem& problem);
  void begin_pass(const PassPrices& prices, PassKind kind);
  void end_pass();
  void after_search();
  void hard_window_pass();
  // After a feasible search of more than kPolishAfterPasses passes: passes with the green
  // windows as hard label checks, at the search's final prices and at the uniform price that
  // cruises to each tuned light's edge; the cheapest feasible path of all is the plan.
  bool polish_pass();
  void recover_best();
  void begin_backtrack(int bank, std::uint8_t* path);
  void backtrack_block();
  void after_backtrack();
  void splice();
  // Cost of the step k of a path (point k → k+1) and its duration.
  double path_step_cost(const std::uint8_t* path, int k, double& dt) const;
  void replay_path();
  // A round's path is in path_ (cost plan_cost_, +inf for none): keep it if it is the cheapest
  // so far, start the next window round, or finish with the kept path.
  void end_round(PlanStatus failure);
  // After the rounds: the short-route search if it applies, then conclude().
  void after_rounds(PlanStatus failure);
  void after_short_route();
  // The kept path becomes the plan (or, without one, the stop-safe fallback).
  void conclude(PlanStatus failure);
  bool next_round();
  // A new round: its passes' bookkeeping reset (the kept plan stays).
  void begin_round();
  // A round's search in the windows assign_, from start prices (null: from zero).
  void begin_round_search(const PassPrices* start);
  // The dual round: after the window rounds, the Lagrangian dual of the kept plan's windows is
  // maximised (DualAscent, pure passes), and one pass with the windows as hard label checks at
  // the best multipliers gives a plan; it is kept if it is cheaper.
  bool dual_round();
  // The green window of light l that the kept plan (replayed into result_) reaches it in,
  // moved by `cycles` cycles and cut at t_min; the kept plan's multipliers as a start; the
  // dual value that proves the kept plan within kDualRoundTolerance.
  ArrivalWindow kept_window(int l, double cycles) const;
  DualMultipliers kept_start() const;
  double dual_stop_at() const;
  // The ascent of a dual round over windows w from multipliers start.
  void begin_dual(const ArrivalWindow* w, const DualMultipliers& start);
  // Dual screening of the window neighbours, after a dual round that did not prove the plan:
  // for each light and direction, the kept plan's windows with that light's moved one cycle.
  // A neighbour no grid path can meet (WindowReachability, sliced) is skipped; the others are
  // narrowed to their reachable range and get a short dual ascent (kScreenPasses). The
  // neighbour with the lowest dual value, if below the kept plan's cost by more than the
  // tolerance, gets a full dual round (ascent, candidates, warm-started search).
  bool screen_round();
  void begin_screen_candidate();
  void after_reach();
  // After a dual round that did not prove the plan: one more search (a round: search, polish,
  // splice) in the kept plan's windows, its prices starting at the dual optimum. The
  // route-order search from zero can end far from it where several lights bind; from it, the
  // search brackets the binding edges where the dual says they are, and the splice lands
  // between the tied paths.
  bool dual_search_round();
  // The dual round's candidate plans: passes with hard windows at scaled best multipliers.
  static constexpr int kDualCandidates = 5;
  void dual_candidate_pass();
  // Window n of light l (position order): [offset + n·cycle, + green), cut at t_min; false if
  // empty or out of reach.
  bool window_of(int l, int n, double& lo, double& hi) const;
  int window_index(int l, double t) const;
  // The rounds' centre: the windows path_ (the plan just kept) reaches each light in.
  void centre_on_path();
  void evaluate_chunk();
  void finish();
  void fail(PlanStatus status);
  void make_stop_fallback(double stop_position_m);

  PlanningProblem problem_{};
  RouteGrid grid_{};
  TransitionTable table_{};
  PricedPass pass_{};
  PriceSearch search_{};
  // Four checkpoint banks: the pass being run, the cheapest feasible pass so far, and the two
  // ends of the final bracket (the near-miss, and the other end, for a splice when no pass
  // was feasible).
  std::array<CheckpointBank, 4> banks_{};
  int run_bank_ = 0;
  int best_bank_ = -1;
  int near_bank_ = -1;
  int far_bank_ = -1;
  double best_cost_ = 0.0;
  double plan_cost_ = 0.0;  // the cost of the final path (best pass, or the splice)
  bool splice_used_ = false;
  int polish_ = 0;  // polish passes begun (polish_pass)
  PassOutcome best_outcome_{};
  bool any_path_ = false;  // some pass reached the route end (ignoring the windows)

  SolveState state_ = SolveState::idle;
  Phase phase_ = Phase::done;
  PassKind kind_ = PassKind::search;
  int cursor_ = 0;  // row / stage / block / point cursor of the current phase
  int passes_ = 0;
  std::uint64_t transitions_ = 0;
  int path_j_ = 0;  // back-track: speed index at the current block's end
  int bt_bank_ = 0;  // back-track: the bank and the path it fills, the block's stages
  int bt_first_ = 0;
  int bt_last_ = 0;
  int bt_stage_ = -1;  // next stage to recompute, −1 before the block's checkpoint is restored
  std::uint8_t* bt_path_ = nullptr;
  std::array<double, kMaxSteps + 1> t_min_{};
  std::array<std::uint8_t, kMaxSteps + 1> path_{};       // the plan's speed indices per point
  std::array<std::uint8_t, kMaxSteps + 1> near_path_{};  // the near-miss path (splice)
  // The cheapest plan over the window rounds.
  std::array<std::uint8_t, kMaxSteps + 1> kept_path_{};
  double kept_cost_ = 0.0;
  bool kept_spliced_ = false;
  std::array<double, kMaxLights> kept_multipliers_{};
  int round_ = 0;       // window rounds started after the free search
  int next_round_ = 0;  // next candidate: light c / 2, one cycle later (c even) or earlier
  bool rounds_wanted_ = false;
  std::array<int, kMaxLights> first_window_{};  // the free search's window per light
  PassOutcome last_search_{};                    // the last search pass's outcome
  WindowAssignment assign_{};
  DualAscent ascent_{};
  std::array<ArrivalWindow, kMaxLights> dual_windows_{};
  bool dual_done_ = false;
  bool dual_search_wanted_ = false;
  bool dual_search_done_ = false;  // the warm-started search after the last dual round ran
  WindowReachability reach_{};
  bool screen_wanted_ = false;
  int screen_next_ = 0;  // next neighbour: light c / 2, one cycle later (c even) or earlier
  std::array<ArrivalWindow, kMaxLights> screen_windows_{};  // the neighbour being screened
  std::array<ArrivalWindow, kMaxLights> screen_best_windows_{};
  DualMultipliers screen_best_nu_{};
  double screen_best_ = 0.0;
  ShortRouteSearch short_route_{};
  bool exhaustive_ = false;
  PlanStatus pending_failure_ = PlanStatus::none;
  int dual_candidate_ = 0;
  PlanResult result_{};
};

// Measured in the benchmark and reported in the README; checked here against the budget.
static_assert(sizeof(DpPlanner) <= kPlannerRamBudget, "DP planner workspace exceeds its RAM budget");

}  // namespace gw::fw

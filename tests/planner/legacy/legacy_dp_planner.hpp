// The time-price-class DP planner the firmware used before its Lagrangian planner, kept
// host-side so that planner_bench measures old and new in the same run (it needs 4.1 MB).
//
// Time handling: this is a time-class DP with a
// time label, NOT an exact (v, t) DP. The state of stage k is the grid speed v_j and a
// *time-price class* c ∈ [0, kTimeClasses). Class c compares the paths that reach (v_j, c) by
// cost + λ_c·t and keeps one, whose exact arrival time t rides along as a label; the red
// penalty, t_max and the per-point t_min are evaluated on that label. λ_0 = 0 (plain cost:
// without lights or binding time limits the DP is exact); the other λ_c are the time prices
// that make kClassSpeedFactors[c]·v* the cheapest cruise speed (v* = the unconstrained best
// cruise speed), so the classes carry lineages that drive slower (λ < 0: wait for a later
// green, respect t_min) or faster (λ > 0: catch an earlier green, t_max) than the free
// optimum. A path may change its class (its time price) only at a light's point, where the
// light has already priced its arrival. Why prices and not delay bins: with delay bins the
// merge keeps the cheapest path per bin, which is the least delayed one, so a lineage can
// never accumulate a bin's width of delay and the DP could not wait for a later green (it
// fell back to stopping). planner_bench reports the cost gap to the exact (v, t) DP.
//
// Per-transition cost depends only on (v_i, v_j) (one grade per route), so it is tabulated once
// per solve; the sweep is then additions, one multiply-add and compares.
//
// Slicing: a work unit is one transition-table row, the first step, one (stage, class) sweep
// (≤ kMaxVelocityPoints·kFanWidth transitions), the back-track, or 256 points of the cost
// evaluation. A solve split into any slices does exactly the same arithmetic in the same order
// as a one-shot solve, so the results are equal bit for bit. kPlannerUnitsPerSlice units fit
// the idle time of one 10 ms period (README).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/planner/plan_result.hpp"
#include "firmware/planner/planning_problem.hpp"
#include "tests/planner/legacy/legacy_config.hpp"

namespace gw::fw::legacy {

enum class LegacySolveState : std::uint8_t { idle = 0, running = 1, done = 2 };

class TimeClassDpPlanner {
 public:
  // Validates and latches the problem (copied) and resets the solve; no work is done yet.
  void start(const PlanningProblem& problem);
  // Performs at most max_work_units units of work. kDone once result() is final.
  LegacySolveState advance(int max_work_units);
  // start + advance to completion.
  const PlanResult& solve(const PlanningProblem& problem);

  LegacySolveState state() const { return state_; }
  const PlanResult& result() const { return result_; }
  std::uint64_t transitions_evaluated() const { return transitions_; }
  int step_count() const { return steps_; }
  int velocity_points() const { return nv_; }

 private:
  enum class Phase : std::uint8_t { table, prices, first_step, sweep, backtrack, evaluate, done };

  bool validate();
  bool latch_t_min(const PlanningProblem& problem);
  void build_table_row(int i);
  void compute_prices();
  void first_step();
  void sweep_class(int k, int b);  // class b of the states of index k → k+1 (k ≥ 1)
  // The non-light case of sweep_class; returns the transitions evaluated.
  std::uint64_t sweep_plain(int k, int b, int i_max, int j_max, double t_limit, double t_min);
  void backtrack();
  void evaluate_chunk();
  void finish();
  void make_stop_fallback(double stop_position_m);
  int speed_index_limit(int point) const;
  int light_at_point(int point) const;
  double t_min_at(int point) const { return point < t_min_count_ ? t_min_[static_cast<unsigned>(point)] : -1e300; }

  PlanningProblem problem_{};
  LegacySolveState state_ = LegacySolveState::idle;
  Phase phase_ = Phase::done;
  int cursor_ = 0;  // row / stage / point cursor of the current phase
  int steps_ = 0;
  int nv_ = 0;
  double dv_ = 0.1;
  double v_top_ = 0.0;
  int t_min_count_ = 0;
  std::array<double, kTimeClasses> lambda_{};
  std::uint64_t transitions_ = 0;
  int final_state_ = -1;
  double final_cost_ = 0.0;
  std::array<int, kMaxLights> light_points_{};

  // Transition table, offset-major: [j − i + kMaxSpeedOffset][i], so that one speed offset is
  // a contiguous row over the source speed i and the sweep's inner loop vectorises. Invalid
  // transitions hold cost +inf (never taken) and dt 0. Per offset, the valid i form the range
  // [off_lo_, off_hi_] (contiguous for these kinematics; table_contiguous_ records it, and the
  // sweep's fast path relies on it).
  std::array<std::array<double, kMaxVelocityPoints>, kFanWidth> cost_table_{};
  std::array<std::array<double, kMaxVelocityPoints>, kFanWidth> dt_table_{};
  std::array<std::int16_t, kFanWidth> off_lo_{};
  std::array<std::int16_t, kFanWidth> off_hi_{};
  bool table_contiguous_ = true;
  double cost_at(int i, int j) const { return cost_table_[static_cast<unsigned>(j - i + kMaxSpeedOffset)][static_cast<unsigned>(i)]; }
  double dt_at(int i, int j) const { return dt_table_[static_cast<unsigned>(j - i + kMaxSpeedOffset)][static_cast<unsigned>(i)]; }
  // Live states of each class in the current row (by stage parity): first/last finite-cost
  // speed index and the range of their time labels (sweep fast path, see dp_sweep.cpp).
  struct LiveRange {
    int lo = 0;
    int hi = -1;
    double t_lo = 0.0;
    double t_hi = 0.0;
  };
  std::array<std::array<LiveRange, kTimeClasses>, 2> live_{};
  void scan_live(int row, int b);
  // Scratch of one (stage, class) sweep: best score per target speed and its winning offset.
  // 16-byte aligned: the sweep's vector pairs start at even targets (dp_sweep.cpp).
  alignas(16) std::array<double, kMaxVelocityPoints> best_score_{};
  alignas(16) std::array<double, kMaxVelocityPoints> best_offset_{};
  // Two rolling rows of the forward DP, class-major (state = c·kMaxVelocityPoints + j): best
  // cost and its path's arrival-time label. Valid within each class's live range (live_).
  std::array<std::array<double, kStates>, 2> cost_{};
  std::array<std::array<double, kStates>, 2> time_{};
  // Comparison score cost + λ_c·t of the row being fed at a light stage (plain stages keep it
  // in best_score_).
  std::array<double, kStates> light_score_{};
  std::array<double, kMaxSteps + 1> t_min_{};
  // back_[k][state] for the state of index k+1: speed offset + 31 of the predecessor.
  std::array<std::array<std::uint8_t, kStates>, kMaxSteps> back_{};
  // At a light's point the class may change: the predecessor's class, per light.
  std::array<std::array<std::uint8_t, kStates>, kMaxLights> light_back_{};
  std::array<std::uint8_t, kMaxSteps + 1> path_{};
  PlanResult result_{};
};

// Measured in the benchmark and reported in the README; checked here against the budget.


}  // namespace gw::fw::legacy

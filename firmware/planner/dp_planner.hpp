// Distance-based DP eco-driving planner (paper §3.1, eq. 6) in fixed memory, runnable in
// bounded slices beside the 10 ms control task.
//
// Time handling (issue 3, "time must be handled honestly"): the state of stage k is the grid
// speed v_j together with a *time class* c ∈ [0, kTimeClasses): c = ⌊(t − T_k)/W⌋, the delay of
// the state's arrival time t behind the earliest possible arrival T_k = t0 + k·ds/v_top, in
// classes of width W = time_class_width_s (the last class is open-ended). Within a (v, c) state
// only the cheapest path survives and its exact arrival time rides along as a label; the red
// penalty and t_max are evaluated on that label. So this is Bellman-optimal over speed × time
// class, not over continuous time: two paths with the same speed and time class are merged even
// if a later light would tell them apart. Without lights the cost does not depend on time and
// the DP is exact; with lights, the benchmark measures the gap to a fine (v, t)-grid reference.
// Keeping kTimeClasses > 1 is what lets the plan slow down for a green that starts later — a
// plain speed-indexed DP keeps only the cheapest (fastest) path per speed and so cannot wait.
//
// Per-transition cost depends only on (v_i, v_j) (one grade per route), so it is tabulated once
// per solve; the sweep is then additions and compares.
//
// Slicing: work units are one transition-table row, one DP stage, the back-track, or 256 points
// of the cost evaluation. A solve split into any slices does exactly the same arithmetic in
// the same order as a one-shot solve, so the results are equal bit for bit.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/planner/plan_result.hpp"
#include "firmware/planner/planning_problem.hpp"

namespace gw::fw {

enum class SolveState : std::uint8_t { kIdle = 0, kRunning = 1, kDone = 2 };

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
  int step_count() const { return steps_; }
  int velocity_points() const { return nv_; }

 private:
  enum class Phase : std::uint8_t { kTable, kFirstStep, kSweep, kBacktrack, kEvaluate, kDone };

  bool validate();
  void build_table_row(int i);
  void first_step();
  void sweep_stage(int k);  // states of index k → k+1 (k ≥ 1)
  void backtrack();
  void evaluate_chunk();
  void finish();
  void make_stop_fallback(double stop_position_m);
  int speed_index_limit(int point) const;
  int light_at_point(int point) const;
  int time_class(double t, int point) const;

  PlanningProblem problem_{};
  SolveState state_ = SolveState::kIdle;
  Phase phase_ = Phase::kDone;
  int cursor_ = 0;  // row / stage / point cursor of the current phase
  int steps_ = 0;
  int nv_ = 0;
  double dv_ = 0.1;
  double v_top_ = 0.0;
  double inv_class_width_ = 0.0;
  std::uint64_t transitions_ = 0;
  int final_state_ = -1;
  double final_cost_ = 0.0;
  std::array<int, kMaxLights> light_points_{};

  // Transition table, indexed [i][j − i + kMaxSpeedOffset].
  std::array<std::array<double, kFanWidth>, kMaxVelocityPoints> cost_table_{};
  std::array<std::array<double, kFanWidth>, kMaxVelocityPoints> dt_table_{};
  std::array<std::int16_t, kMaxVelocityPoints> j_lo_{};
  std::array<std::int16_t, kMaxVelocityPoints> j_hi_{};
  // Two rolling rows of the forward DP: best cost and its path's arrival-time label.
  std::array<std::array<double, kStates>, 2> cost_{};
  std::array<std::array<double, kStates>, 2> time_{};
  // back_[k][state] for the state of index k+1: (speed offset + 31) | (class step << 6).
  std::array<std::array<std::uint8_t, kStates>, kMaxSteps> back_{};
  std::array<std::uint8_t, kMaxSteps + 1> path_{};
  PlanResult result_{};
};

// Measured in the benchmark and reported in the README; checked here against the budget.
static_assert(sizeof(DpPlanner) <= kPlannerRamBudget, "DP planner workspace exceeds its RAM budget");

}  // namespace gw::fw

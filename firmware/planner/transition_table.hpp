// The step costs of one planning problem, tabulated once per solve. Per-step cost and duration
// depend only on the speed pair (v_i, v_j) (one grade per route, paper eq. 6), so the DP's
// inner loop reads them instead of evaluating the energy model.
//
// Layout: offset-major and compact. For a speed offset o = j − i, the valid sources i form one
// contiguous range [lo(o), hi(o)] (acceleration limits are a band in v², so the valid pairs of an
// offset are contiguous; build() refuses a problem where they are not), stored consecutively
// from base(o). One offset is then a contiguous run over the source speed, which the sweep's
// inner loop walks with unit stride (priced_pass.cpp).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/planner/planner_config.hpp"
#include "firmware/planner/planning_problem.hpp"

namespace gw::fw {

class TransitionTable {
 public:
  // Lays the table out for a grid of nv speeds at dv: which steps are valid (acceleration
  // limits only, no energy model) and where each offset's run starts. Returns false if the
  // valid steps exceed kMaxTransitions or an offset's valid sources are not contiguous.
  bool layout(const PlanningProblem& p, int nv, double dv);
  // Fills row i (every valid step from v_i) with its cost and duration; rows in any order.
  void fill_row(const PlanningProblem& p, int i);
  // Scores of one price: priced = cost_weight·cost + lambda·dt, for every entry.
  void price(double cost_weight, double lambda);

  int lo(int slot) const { return lo_[static_cast<unsigned>(slot)]; }
  int hi(int slot) const { return hi_[static_cast<unsigned>(slot)]; }
  // Entry of source i in the offset slot (slot = offset + kMaxSpeedOffset), lo ≤ i ≤ hi.
  int entry(int slot, int i) const { return base_[static_cast<unsigned>(slot)] + i - lo(slot); }
  const double* cost() const { return cost_.data(); }
  const double* dt() const { return dt_.data(); }
  const double* priced() const { return priced_.data(); }
  // Cost and duration of the step i → j (must be valid).
  double cost_of(int i, int j) const { return cost_[static_cast<unsigned>(entry(j - i + kMaxSpeedOffset, i))]; }
  double dt_of(int i, int j) const { return dt_[static_cast<unsigned>(entry(j - i + kMaxSpeedOffset, i))]; }
  bool valid(int i, int j) const;
  int entries() const { return used_; }

 private:
  int nv_ = 0;
  double dv_ = 0.1;
  int used_ = 0;
  std::array<std::int16_t, kFanWidth> lo_{};
  std::array<std::int16_t, kFanWidth> hi_{};
  std::array<std::int16_t, kFanWidth> base_{};
  std::array<double, kMaxTransitions> cost_{};
  std::array<double, kMaxTransitions> dt_{};
  std::array<double, kMaxTransitions> priced_{};
};

}  // namespace gw::fw

#include "firmware/planner/transition_table.hpp"

#include <limits>

#include "firmware/planner/step_cost.hpp"

namespace gw::fw {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

bool TransitionTable::valid(int i, int j) const {
  const int slot = j - i + kMaxSpeedOffset;
  if (slot < 0 || slot >= kFanWidth || j < 0 || j >= nv_) return false;
  return lo(slot) <= i && i <= hi(slot);
}

bool TransitionTable::layout(const PlanningProblem& p, int nv, double dv) {
  nv_ = nv;
  dv_ = dv;
  used_ = 0;
  for (int slot = 0; slot < kFanWidth; ++slot) {
    const int off = slot - kMaxSpeedOffset;
    int lo = -1;
    int hi = -2;
    bool gap = false;
    for (int i = 0; i < nv; ++i) {
      const int j = i + off;
      if (j < 0 || j >= nv || !step_valid(p, i * dv, j * dv)) continue;
      if (lo < 0) {
        lo = i;
      } else if (hi != i - 1) {
        gap = true;
      }
      hi = i;
    }
    if (gap) return false;
    if (lo < 0) {
      lo_[u(slot)] = 0;
      hi_[u(slot)] = -1;
      base_[u(slot)] = static_cast<std::int16_t>(used_);
      continue;
    }
    if (used_ + (hi - lo + 1) > kMaxTransitions) return false;
    lo_[u(slot)] = static_cast<std::int16_t>(lo);
    hi_[u(slot)] = static_cast<std::int16_t>(hi);
    base_[u(slot)] = static_cast<std::int16_t>(used_);
    used_ += hi - lo + 1;
  }
  return true;
}

void TransitionTable::fill_row(const PlanningProblem& p, int i) {
  for (int slot = 0; slot < kFanWidth; ++slot) {
    if (i < lo(slot) || i > hi(slot)) continue;
    const int j = i + slot - kMaxSpeedOffset;
    const StepTerms s = step_terms(p, i * dv_, j * dv_);
    const unsigned e = u(entry(slot, i));
    cost_[e] = s.valid ? weighted_cost(p.weights, s) : kInf;
    dt_[e] = s.valid ? s.dt_s : 0.0;
  }
}

void TransitionTable::price(double cost_weight, double lambda) {
  for (int e = 0; e < used_; ++e) {
    priced_[u(e)] = cost_weight * cost_[u(e)] + lambda * dt_[u(e)];
  }
}

}  // namespace gw::fw

#include "firmware/planner/dual_ascent.hpp"

#include <cmath>
#include <limits>

namespace gw::fw {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Sweeps over the directions, bracketing steps and tangent steps of one line search.
constexpr int kSweeps = 3;
constexpr int kBracketSteps = 40;
constexpr int kLineIterations = 14;
unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

PassPrices DualAscent::prices_of(const DualMultipliers& x) const {
  PassPrices prices;
  prices.cost_weight = 1.0;
  double sum = x[u(kDualEnd)];
  for (int s = grid_->light_count; s >= 0; --s) {
    if (s < grid_->light_count && s < fixed_) sum += x[u(s)];
    prices.segment[u(s)] = sum;
  }
  return prices;
}

double DualAscent::value_of(const DualMultipliers& x, const PassOutcome& o) const {
  if (!o.found) return kInf;
  const PlanningProblem& p = *grid_->problem;
  const double t0 = p.t0_s;
  double value = o.score + x[u(kDualEnd)] * (t0 - p.t_max_s);
  for (int l = 0; l < fixed_; ++l) {
    const double n = x[u(l)];
    const double h = n > 0.0 ? n * windows_[u(l)].b : n * windows_[u(l)].a;
    value += n * t0 - h;
  }
  return value;
}

// One-sided derivative of L at x along d, from the pass outcome at x: Σ_c d_c·∂L/∂ν_c, where
// at a kink of h_ℓ (ν_ℓ = 0) the side that d moves into is taken.
double DualAscent::slope(const DualMultipliers& x, const DualMultipliers& d, const PassOutcome& o) const {
  double sum = 0.0;
  for (int c = 0; c < fixed_; ++c) {
    if (d[u(c)] == 0.0) continue;
    const double t = o.light_time[u(c)];
    const ArrivalWindow& w = windows_[u(c)];
    const bool upper = x[u(c)] > 0.0 || (x[u(c)] == 0.0 && d[u(c)] > 0.0);
    sum += d[u(c)] * (upper ? t - w.b : t - w.a);
  }
  if (d[u(kDualEnd)] != 0.0) sum += d[u(kDualEnd)] * (o.end_time_s - grid_->problem->t_max_s);
  return sum;
}

DualMultipliers DualAscent::direction(int index) const {
  DualMultipliers d{};
  d.fill(0.0);
  if (index <= fixed_) {
    d[u(index == fixed_ ? kDualEnd : index)] = 1.0;
  } else if (index <= 2 * fixed_) {
    const int s = index - fixed_;
    d[u(s == fixed_ ? kDualEnd : s)] = 1.0;
    d[u(s - 1)] = -1.0;
  } else {
    // The subgradient: the ascent direction of every term at once (ν_end held at 0 if it
    // would go below).
    DualMultipliers unit{};
    for (int c = 0; c <= fixed_; ++c) {
      const int i = c == fixed_ ? kDualEnd : c;
      unit.fill(0.0);
      unit[u(i)] = 1.0;
      const double up = slope(nu_, unit, best_o_);
      unit[u(i)] = -1.0;
      const double down = slope(nu_, unit, best_o_);
      d[u(i)] = up > 0.0 ? up : (down > 0.0 ? -down : 0.0);
    }
    if (d[u(kDualEnd)] < 0.0 && nu_[u(kDualEnd)] <= 0.0) d[u(kDualEnd)] = 0.0;
  }
  return d;
}

void DualAscent::begin(const RouteGrid& grid, const ArrivalWindow* windows, int fixed, const DualMultipliers& start,
                       double stop_at, int max_passes) {
  grid_ = &grid;
  fixed_ = fixed;
  for (int l = 0; l < fixed; ++l) windows_[u(l)] = windows[l];
  stop_at_ = stop_at;
  max_passes_ = max_passes;
  passes_ = 0;
  nu_ = start;
  best_ = -kInf;
  best_o_ = PassOutcome{};
  phase_ = Phase::start;
  prices_ = prices_of(nu_);
}

void DualAscent::begin_sweep() {
  sweep_moved_ = false;
  dir_ = 0;
  negated_ = false;
  begin_line(direction(0));
}

// The 1-D maximisation of L along nu_ + s·d, s ≥ 0 (s ≤ s_max keeps ν_end ≥ 0): bracketing by
// doubling steps, then tangent intersections of the bracket ends (advance / update).
void DualAscent::begin_line(const DualMultipliers& d) {
  d_ = d;
  line_moved_ = false;
  phase_ = Phase::line_done;
  const double g0 = slope(nu_, d_, best_o_);
  if (!(g0 > 0.0)) return;
  s_max_ = kInf;
  if (d_[u(kDualEnd)] < 0.0) s_max_ = nu_[u(kDualEnd)] / -d_[u(kDualEnd)];
  if (!(s_max_ > 0.0)) return;
  double scale = 0.0;
  double norm = 0.0;
  for (int c = 0; c <= kDualEnd; ++c) {
    scale = std::fmax(scale, std::fabs(nu_[u(c)]));
    norm = std::fmax(norm, std::fabs(d_[u(c)]));
  }
  origin_ = nu_;
  lo_s_ = 0.0;
  lo_val_ = best_;
  lo_g_ = g0;
  hi_s_ = hi_val_ = hi_g_ = 0.0;
  step_ = 0.05 * (1.0 + scale) / norm;
  iterations_ = 0;
  phase_ = Phase::bracket;
}

void DualAscent::take(double val, const PassOutcome& o) {
  if (val > best_) {
    best_ = val;
    best_o_ = o;
    nu_ = trial_;
    line_moved_ = true;
  }
}

bool DualAscent::update(const PassOutcome& o) {
  ++passes_;
  if (phase_ == Phase::start) {
    best_ = value_of(nu_, o);
    best_o_ = o;
    sweep_ = 0;
    if (best_ < stop_at_) {
      begin_sweep();
    } else {
      phase_ = Phase::done;
    }
    return advance();
  }
  const double val = value_of(trial_, o);
  const double g = slope(trial_, d_, o);
  take(val, o);
  if (phase_ == Phase::bracket) {
    ++iterations_;
    if (!std::isfinite(val)) {
      phase_ = Phase::line_done;
    } else if (g > 0.0 && !clipped_) {
      lo_s_ = trial_s_;
      lo_val_ = val;
      lo_g_ = g;
      step_ *= 2.0;
    } else if (g > 0.0) {
      phase_ = Phase::line_done;  // the slope is still positive at the ν_end = 0 limit
    } else {
      hi_s_ = trial_s_;
      hi_val_ = val;
      hi_g_ = g;
      iterations_ = 0;
      phase_ = Phase::tangent;
    }
  } else if (phase_ == Phase::tangent) {
    ++iterations_;
    if (g > 0.0) {
      lo_s_ = trial_s_;
      lo_val_ = val;
      lo_g_ = g;
    } else {
      hi_s_ = trial_s_;
      hi_val_ = val;
      hi_g_ = g;
    }
    if (g == 0.0) phase_ = Phase::line_done;
  }
  return advance();
}

// The trial point origin + s·d (ν_end kept ≥ 0) as the next pass, unless the pass limit is
// reached (then the ascent ends).
bool DualAscent::propose(double s) {
  trial_s_ = s;
  for (int c = 0; c <= kDualEnd; ++c) trial_[u(c)] = origin_[u(c)] + s * d_[u(c)];
  if (trial_[u(kDualEnd)] < 0.0) trial_[u(kDualEnd)] = 0.0;
  if (passes_ >= max_passes_) {
    phase_ = Phase::done;
    return false;
  }
  prices_ = prices_of(trial_);
  return true;
}

bool DualAscent::advance() {
  for (;;) {
    switch (phase_) {
      case Phase::start:
        return true;
      case Phase::done:
        return false;
      case Phase::bracket: {
        if (iterations_ >= kBracketSteps || best_ >= stop_at_) {
          phase_ = Phase::line_done;
          break;
        }
        double s = lo_s_ + step_;
        clipped_ = s >= s_max_;
        if (clipped_) s = s_max_;
        return propose(s);
      }
      case Phase::tangent: {
        if (iterations_ >= kLineIterations || best_ >= stop_at_) {
          phase_ = Phase::line_done;
          break;
        }
        // Tangent lines at the bracket ends meet above the maximum of the concave L.
        double s = 0.5 * (lo_s_ + hi_s_);
        if (lo_g_ != hi_g_) {
          const double cross = (hi_val_ - lo_val_ + lo_g_ * lo_s_ - hi_g_ * hi_s_) / (lo_g_ - hi_g_);
          const double top = lo_val_ + lo_g_ * (cross - lo_s_);
          if (top - best_ <= 1e-9 * (1.0 + std::fabs(best_))) {
            phase_ = Phase::line_done;
            break;
          }
          if (cross > lo_s_ && cross < hi_s_) s = cross;
        }
        return propose(s);
      }
      case Phase::line_done: {
        if (!line_moved_ && !negated_ && retried(dir_)) {
          negated_ = true;
          DualMultipliers d = direction(dir_);
          for (double& x : d) x = -x;
          begin_line(d);
          break;
        }
        if (line_moved_) sweep_moved_ = true;
        ++dir_;
        negated_ = false;
        if (dir_ < direction_count()) {
          begin_line(direction(dir_));
          break;
        }
        ++sweep_;
        if (!sweep_moved_ || sweep_ >= kSweeps || best_ >= stop_at_) {
          phase_ = Phase::done;
          return false;
        }
        begin_sweep();
        break;
      }
    }
  }
}

}  // namespace gw::fw

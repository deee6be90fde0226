// The forward sweep of the DP planner (paper eq. 6): stage 0 from the exact start speed, then
// one (stage, class) work unit at a time. See dp_planner.hpp, "Time handling".
#include <cmath>
#include <limits>

#include "tests/planner/legacy/legacy_dp_planner.hpp"
#include "firmware/planner/step_cost.hpp"

namespace gw::fw::legacy {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kV = kMaxVelocityPoints;

unsigned u(int i) { return static_cast<unsigned>(i); }

// Relaxation of one speed offset over n consecutive source speeds (the sweep's inner loop).
// Element m: source i = i0 + m, target j = i + offset; best/stamp point at the target of m = 0.
// Arithmetic and comparison are those of the textbook loop (c = c0 + Δc, t = t0 + Δt,
// s = c + λ·t, take if s < best), so the winner is the same. Instead of the winner's offset
// the pass writes its stamp (passes are numbered 1, 2, … in sweep order) as a running max:
// the last pass that strictly improved a target is its winner, and its cost and time are
// recomputed once per target afterwards. Written so that GCC -O3 vectorises it with SSE2 alone
// (checked with -fopt-info-vec): "s < best ? s : best" becomes minpd, std::isless is the quiet
// compare GCC if-converts (a bare "<" may trap on NaN, and GCC 12 then keeps a branch), and
// the stamp select is an and-not plus maxpd. No NaN can arise (operands finite or +inf).
void relax_unchecked(const double* __restrict c0, const double* __restrict t0, const double* __restrict dc,
                     const double* __restrict dt, double* __restrict best, double* __restrict stamp, int n,
                     double lambda, double pass) {
  for (int m = 0; m < n; ++m) {
    const double s = (c0[m] + dc[m]) + lambda * (t0[m] + dt[m]);
    const double old_best = best[m];
    const double old_stamp = stamp[m];
    best[m] = s < old_best ? s : old_best;
    const double w = std::isless(s, old_best) ? pass : 0.0;
    stamp[m] = w > old_stamp ? w : old_stamp;
  }
}

// Class 0 (λ = 0): s = c + 0·t equals c for every finite or infinite c (up to the sign of a
// zero, which no comparison sees), so the time label is not needed to pick the winner.
void relax_cost_only(const double* __restrict c0, const double* __restrict dc, double* __restrict best,
                     double* __restrict stamp, int n, double pass) {
  for (int m = 0; m < n; ++m) {
    const double s = c0[m] + dc[m];
    const double old_best = best[m];
    const double old_stamp = stamp[m];
    best[m] = s < old_best ? s : old_best;
    const double w = std::isless(s, old_best) ? pass : 0.0;
    stamp[m] = w > old_stamp ? w : old_stamp;
  }
}

// The same with the time window t_min ≤ t ≤ t_limit checked per transition.
void relax_checked(const double* __restrict c0, const double* __restrict t0, const double* __restrict dc,
                   const double* __restrict dt, double* __restrict best, double* __restrict stamp, int n,
                   double lambda, double pass, double t_limit, double t_min) {
  for (int m = 0; m < n; ++m) {
    const double t = t0[m] + dt[m];
    const double s = (c0[m] + dc[m]) + lambda * t;
    const double old_best = best[m];
    const double old_stamp = stamp[m];
    const bool take = std::isless(s, old_best) & std::islessequal(t, t_limit) & std::isgreaterequal(t, t_min);
    best[m] = take ? s : old_best;
    const double w = take ? pass : 0.0;
    stamp[m] = w > old_stamp ? w : old_stamp;
  }
}
}  // namespace

// Stage 0 leaves the exact (possibly off-grid) start speed v0, so it is priced directly; every
// class starts with the same paths.
void TimeClassDpPlanner::first_step() {
  std::array<double, kStates>& cost = cost_[1];
  std::array<double, kStates>& time = time_[1];
  cost.fill(kInf);
  time.fill(0.0);
  const int j_max = speed_index_limit(1);
  const int light = light_at_point(1);
  const double t_limit = problem_.t_max_s - (steps_ - 1) * problem_.ds_m / v_top_;
  const double t_min = t_min_at(1);
  for (int j = 0; j <= j_max; ++j) {
    const StepTerms s = step_terms(problem_, problem_.v0_mps, j * dv_);
    ++transitions_;
    if (!s.valid) continue;
    const double t = problem_.t0_s + s.dt_s;
    if (t > t_limit || t < t_min) continue;
    double c = weighted_cost(problem_.weights, s);
    if (light >= 0 && !problem_.lights[u(light)].is_green(t)) c += problem_.weights.red_penalty;
    for (int b = 0; b < kTimeClasses; ++b) {
      cost[u(b * kV + j)] = c;
      time[u(b * kV + j)] = t;
    }
  }
  for (int b = 0; b < kTimeClasses; ++b) scan_live(1, b);
}

// Live range of class b in row (stage parity) `row`: finite-cost speeds and their time labels.
void TimeClassDpPlanner::scan_live(int row, int b) {
  const double* cost = cost_[u(row)].data() + b * kV;
  const double* time = time_[u(row)].data() + b * kV;
  LiveRange live;
  live.lo = nv_;
  for (int j = 0; j < nv_; ++j) {
    if (!(cost[j] < kInf)) continue;
    if (live.hi < 0) {
      live.lo = j;
      live.t_lo = time[j];
      live.t_hi = time[j];
    }
    live.hi = j;
    live.t_lo = time[j] < live.t_lo ? time[j] : live.t_lo;
    live.t_hi = time[j] > live.t_hi ? time[j] : live.t_hi;
  }
  live_[u(row)][u(b)] = live;
}

// Class b of stage k → k+1. The first class of a stage clears the next row; at a light's
// point every class of the next row is fed (a path may change its time price there).
void TimeClassDpPlanner::sweep_class(int k, int b) {
  const int cur = k & 1;
  const int nxt = (k + 1) & 1;
  const double* cost = cost_[u(cur)].data() + b * kV;
  const double* time = time_[u(cur)].data() + b * kV;
  std::array<std::uint8_t, kStates>& back = back_[u(k)];
  const int i_max = speed_index_limit(k);
  const int j_max = speed_index_limit(k + 1);
  const int light = light_at_point(k + 1);
  // A light stage feeds every class of the next row in any order, so that row starts empty.
  // (Plain stages write their class's row themselves, see sweep_plain.)
  if (b == 0 && light >= 0) {
    cost_[u(nxt)].fill(kInf);
    light_score_.fill(kInf);
  }
  // Arrival no later than t_max even at top speed for the rest of the route; no earlier than
  // the point's t_min.
  const double t_limit = problem_.t_max_s - (steps_ - k - 1) * problem_.ds_m / v_top_;
  const double t_min = t_min_at(k + 1);
  std::uint64_t transitions = 0;
  if (light < 0) {
    transitions = sweep_plain(k, b, i_max, j_max, t_limit, t_min);
  } else {
    const gw::model::SignalTiming& signal = problem_.lights[u(light)];
    const double red_penalty = problem_.weights.red_penalty;
    std::array<std::uint8_t, kStates>& light_back = light_back_[u(light)];
    // Only the live range of the row is valid (plain stages leave stale entries outside it).
    const LiveRange& live = live_[u(cur)][u(b)];
    const int i_hi = live.hi < i_max ? live.hi : i_max;
    for (int i = live.lo; i <= i_hi; ++i) {
      const double c0 = cost[i];
      if (c0 == kInf) continue;
      const double t0 = time[i];
      const int lo = i - kMaxSpeedOffset > 0 ? i - kMaxSpeedOffset : 0;
      const int hi = i + kMaxSpeedOffset < j_max ? i + kMaxSpeedOffset : j_max;
      for (int j = lo; j <= hi; ++j) {
        const double step_cost = cost_at(i, j);
        if (!(step_cost < kInf)) continue;
        ++transitions;
        const double t = t0 + dt_at(i, j);
        if (t > t_limit || t < t_min) continue;
        double c = c0 + step_cost;
        // The signal lookup (an fmod) is the expensive part of a light unit. With a penalty
        // ≥ 0 a transition that wins no class without it wins none with it ((c + P) + λt ≥
        // c + λt: rounding is monotone), so it is skipped then; same decisions as always
        // looking the signal up.
        if (red_penalty >= 0.0) {
          bool wins = false;
          for (int b2 = 0; b2 < kTimeClasses; ++b2) {
            wins = wins || c + lambda_[u(b2)] * t < light_score_[u(b2 * kV + j)];
          }
          if (!wins) continue;
        }
        if (!signal.is_green(t)) c += red_penalty;
        for (int b2 = 0; b2 < kTimeClasses; ++b2) {
          const unsigned to = u(b2 * kV + j);
          const double s = c + lambda_[u(b2)] * t;
          if (s < light_score_[to]) {
            light_score_[to] = s;
            cost_[u(nxt)][to] = c;
            time_[u(nxt)][to] = t;
            back[to] = static_cast<std::uint8_t>(j - i + kMaxSpeedOffset);
            light_back[to] = static_cast<std::uint8_t>(b);
          }
        }
      }
    }
    // Every class of the next row was fed: refresh their live ranges after the last class.
    if (b == kTimeClasses - 1) {
      for (int b2 = 0; b2 < kTimeClasses; ++b2) scan_live(nxt, b2);
    }
  }
  transitions_ += transitions;
}

}  // namespace gw::fw::legacy

namespace gw::fw::legacy {

// Class b of stage k → k+1 without a light: only class b of the next row is fed. Offset-major
// ("pull by diagonal"): for each speed offset from +kMaxSpeedOffset down to −kMaxSpeedOffset,
// relax every live source speed at once. For a fixed target j the sources are then visited in
// ascending i, as in the textbook loop, so strict-less ties resolve to the same (lowest) i and
// the result is bit-identical to it.
//
// Time window: when even the latest live label plus the offset's longest step (its first valid
// source: Δt = 2·ds/(v_i + v_j) falls with i, and rounding is monotone) stays ≤ t_limit, and the
// earliest plus the shortest step stays ≥ t_min, no transition of the pass can violate it and
// the unchecked kernel runs; otherwise every transition is checked. Same decisions either way.
std::uint64_t TimeClassDpPlanner::sweep_plain(int k, int b, int i_max, int j_max, double t_limit, double t_min) {
  const int cur = k & 1;
  const int nxt = (k + 1) & 1;
  const LiveRange& live = live_[u(cur)][u(b)];
  LiveRange& next_live = live_[u(nxt)][u(b)];
  const int i_lo = live.lo;
  const int i_hi = live.hi < i_max ? live.hi : i_max;
  next_live = LiveRange{};
  if (i_lo > i_hi) return 0;
  const double* cost = cost_[u(cur)].data() + b * kV;
  const double* time = time_[u(cur)].data() + b * kV;
  const double lambda = lambda_[u(b)];
  double* best = best_score_.data();
  double* win = best_offset_.data();
  const int j_first = i_lo - kMaxSpeedOffset > 0 ? i_lo - kMaxSpeedOffset : 0;
  const int j_last = i_hi + kMaxSpeedOffset < j_max ? i_hi + kMaxSpeedOffset : j_max;
  for (int j = j_first; j <= j_last; ++j) {
    best[j] = kInf;
    win[j] = 0.0;
  }
  std::uint64_t transitions = 0;
  for (int slot = kFanWidth - 1; slot >= 0; --slot) {
    const int off = slot - kMaxSpeedOffset;
    const int a = i_lo > off_lo_[u(slot)] ? i_lo : off_lo_[u(slot)];
    int z = i_hi < off_hi_[u(slot)] ? i_hi : off_hi_[u(slot)];
    z = z < j_max - off ? z : j_max - off;
    if (a > z) continue;
    const int n = z - a + 1;
    transitions += static_cast<std::uint64_t>(n);
    const double* dc = cost_table_[u(slot)].data() + a;
    const double* dt = dt_table_[u(slot)].data() + a;
    const bool inside = table_contiguous_ && live.t_hi + dt[0] <= t_limit && live.t_lo + dt[n - 1] >= t_min;
    const double pass = static_cast<double>(kFanWidth - slot);  // 1, 2, … in sweep order
    // Start the vector loop at an even target, so that every pass loads and stores the same
    // 16-byte pairs of best/stamp: a pair load straddling two stores of the previous pass
    // (offset one less) cannot be store-forwarded and stalls. An odd first target is peeled.
    const int peel = (a + off) & 1;
    if (inside && lambda == 0.0) {
      if (peel != 0) relax_cost_only(cost + a, dc, best + a + off, win + a + off, 1, pass);
      relax_cost_only(cost + a + peel, dc + peel, best + a + off + peel, win + a + off + peel, n - peel, pass);
    } else if (inside) {
      if (peel != 0) relax_unchecked(cost + a, time + a, dc, dt, best + a + off, win + a + off, 1, lambda, pass);
      relax_unchecked(cost + a + peel, time + a + peel, dc + peel, dt + peel, best + a + off + peel,
                      win + a + off + peel, n - peel, lambda, pass);
    } else {
      relax_checked(cost + a, time + a, dc, dt, best + a + off, win + a + off, n, lambda, pass, t_limit, t_min);
    }
  }
  // Winners: recompute cost and time with the loop's arithmetic and store back-pointers. Only
  // [j_first, j_last] of the next row is written (inf where nothing arrived); entries outside
  // it are stale and never read, because every reader of a row stays in its live range.
  double* next_cost = cost_[u(nxt)].data() + b * kV;
  double* next_time = time_[u(nxt)].data() + b * kV;
  std::uint8_t* next_back = back_[u(k)].data() + b * kV;
  int lo = nv_;
  int hi = -1;
  double t_lo = kInf;
  double t_hi = -kInf;
  for (int j = j_first; j <= j_last; ++j) {
    if (!(best[j] < kInf)) {
      next_cost[j] = kInf;
      continue;
    }
    const int slot = kFanWidth - static_cast<int>(win[j]);
    const int i = j - (slot - kMaxSpeedOffset);
    const double c = cost[i] + cost_table_[u(slot)][u(i)];
    const double t = time[i] + dt_table_[u(slot)][u(i)];
    next_cost[j] = c;
    next_time[j] = t;
    next_back[j] = static_cast<std::uint8_t>(slot);
    lo = lo < j ? lo : j;
    hi = j;
    t_lo = t < t_lo ? t : t_lo;
    t_hi = t > t_hi ? t : t_hi;
  }
  next_live.lo = lo;
  next_live.hi = hi;
  next_live.t_lo = t_lo;
  next_live.t_hi = t_hi;
  return transitions;
}

}  // namespace gw::fw::legacy

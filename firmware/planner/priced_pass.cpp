#include "firmware/planner/priced_pass.hpp"

#include <cmath>
#include <limits>

#include "firmware/planner/step_cost.hpp"

namespace gw::fw {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kV = kMaxVelocityPoints;

unsigned u(int i) { return static_cast<unsigned>(i); }

// Relaxation of one speed offset over n consecutive source speeds (the inner loop). Element m:
// source i = i0 + m, target j = i + offset; `best`/`stamp` point at the target of m = 0. The
// pass writes its stamp (offset passes are numbered 1, 2, … in sweep order) as a running max,
// so the last pass that strictly improved a target is its winner; the winner's labels are
// recomputed once per target afterwards. Written so that GCC -O3 vectorises it with SSE2 alone:
// "s < best ? s : best" is minpd, std::isless the quiet compare GCC if-converts, the stamp an
// and-not plus maxpd. Operands are finite or +inf, so no NaN arises.
void relax(const double* __restrict score, const double* __restrict priced, double* __restrict best,
           double* __restrict stamp, int n, double pass) {
  for (int m = 0; m < n; ++m) {
    const double s = score[m] + priced[m];
    const double old_best = best[m];
    const double old_stamp = stamp[m];
    best[m] = s < old_best ? s : old_best;
    const double w = std::isless(s, old_best) ? pass : 0.0;
    stamp[m] = w > old_stamp ? w : old_stamp;
  }
}

// The same, taking only transitions whose time label lies in [lo, hi).
void relax_window(const double* __restrict score, const double* __restrict time, const double* __restrict priced,
                  const double* __restrict dt, double* __restrict best, double* __restrict stamp, int n, double pass,
                  double lo, double hi) {
  for (int m = 0; m < n; ++m) {
    const double t = time[m] + dt[m];
    const double s = score[m] + priced[m];
    const double old_best = best[m];
    const double old_stamp = stamp[m];
    const bool take = std::isless(s, old_best) & std::isgreaterequal(t, lo) & std::isless(t, hi);
    best[m] = take ? s : old_best;
    const double w = take ? pass : 0.0;
    stamp[m] = w > old_stamp ? w : old_stamp;
  }
}

// Time intervals [lo, hi) a label at a point may take: the time checks, cut by the green
// windows of the light there (if checked). Returns the count (≤ kMaxIntervals) written.
constexpr int kMaxIntervals = 8;
int allowed_intervals(const RouteGrid& g, const PassPrices& prices, int point, double reach_lo, double reach_hi,
                      std::array<double, kMaxIntervals>& lo, std::array<double, kMaxIntervals>& hi) {
  double a = -kInf;
  double b = kInf;
  const int light_here = g.light_at(point);
  if (prices.check_time) {
    // At a light's point t_min belongs to the light's arrival constraint, which the price
    // search handles (or check_windows, below); elsewhere it is checked on the label.
    if (light_here < 0 || prices.check_windows) a = g.t_min_at(point);
    b = std::nextafter(g.t_limit_at(point), kInf);
  }
  const int light = prices.check_windows ? light_here : -1;
  if (light < 0) {
    lo[0] = a;
    hi[0] = b;
    return 1;
  }
  const gw::model::SignalTiming& s = g.light(light);
  const double cycle = s.cycle_s();
  const double from = reach_lo > a ? reach_lo : a;
  const double to = reach_hi < b ? reach_hi : b;
  int n = 0;
  if (!(from <= to)) return 0;
  double w = std::floor((from - s.offset_s) / cycle);
  for (; n < kMaxIntervals; w += 1.0) {
    const double g0 = s.offset_s + w * cycle;
    if (g0 > to) break;
    const double g1 = g0 + s.green_s;
    const double t_min = g.t_min_at(point);
    const double floor = a > t_min ? a : t_min;
    const double x = g0 > floor ? g0 : floor;
    const double y = g1 < b ? g1 : b;
    if (x < y) {
      lo[u(n)] = x;
      hi[u(n)] = y;
      ++n;
    }
  }
  return n;
}
}  // namespace

void PricedPass::begin(const RouteGrid& grid, TransitionTable& table, const PassPrices& prices, CheckpointBank* bank) {
  grid_ = &grid;
  table_ = &table;
  prices_ = prices;
  bank_ = bank;
  priced_segment_ = -1;
  recording_ = false;
  block_first_ = 0;
  light_row_min_.fill(kInf);
  if (bank_ != nullptr) bank_->prices = prices;
}

void PricedPass::ensure_priced(int k) {
  const int seg = grid_->segment_of_step(k);
  if (seg == priced_segment_) return;
  table_->price(prices_.cost_weight, prices_.segment[u(seg)]);
  priced_segment_ = seg;
}

std::uint32_t PricedPass::stage(int k) {
  if (k == 0) {
    first_stage();
    return static_cast<std::uint32_t>(grid_->speed_limit_index(1) + 1);
  }
  return sweep(k);
}

// Stage 0 leaves the exact (possibly off-grid) start speed v0, so it is priced directly.
void PricedPass::first_stage() {
  const RouteGrid& g = *grid_;
  const PlanningProblem& p = *g.problem;
  double* score = score_[1].data();
  double* time = time_[1].data();
  double* cost = cost_[1].data();
  for (int j = 0; j < kV; ++j) score[j] = kInf;
  const int j_max = g.speed_limit_index(1);
  const double lambda = prices_.segment[0];
  std::array<double, kMaxIntervals> lo{};
  std::array<double, kMaxIntervals> hi{};
  const int light = g.light_at(1);
  for (int j = 0; j <= j_max; ++j) {
    const StepTerms s = step_terms(p, p.v0_mps, j * g.dv);
    if (!s.valid) continue;
    const double t = p.t0_s + s.dt_s;
    const int n = allowed_intervals(g, prices_, 1, t, t, lo, hi);
    bool ok = false;
    for (int w = 0; w < n; ++w) ok = ok || (t >= lo[u(w)] && t < hi[u(w)]);
    if (!ok) continue;
    const double c = weighted_cost(p.weights, s);
    score[j] = prices_.cost_weight * c + lambda * s.dt_s;
    time[j] = t;
    cost[j] = prices_.cost_weight * c;
    if (light >= 0) light_time_[1][u(light)][u(j)] = t;
  }
  scan_live(1);
  if (light >= 0 && live_[1].hi >= 0) light_row_min_[u(light)] = live_[1].t_lo;
  store_checkpoint(1);
}

void PricedPass::scan_live(int row) {
  const double* score = score_[u(row)].data();
  const double* time = time_[u(row)].data();
  LiveRange live;
  live.lo = grid_->nv;
  for (int j = 0; j < grid_->nv; ++j) {
    if (!(score[j] < kInf)) continue;
    if (live.hi < 0) {
      live.lo = j;
      live.t_lo = time[j];
      live.t_hi = time[j];
    }
    live.hi = j;
    live.t_lo = time[j] < live.t_lo ? time[j] : live.t_lo;
    live.t_hi = time[j] > live.t_hi ? time[j] : live.t_hi;
  }
  live_[u(row)] = live;
}

void PricedPass::store_checkpoint(int point) {
  if (bank_ == nullptr || recording_ || (point - 1) % kCheckpointStride != 0) return;
  const int c = (point - 1) / kCheckpointStride;
  const int row = point & 1;
  bank_->score[u(c)] = score_[u(row)];
  bank_->time[u(c)] = time_[u(row)];
  bank_->live[u(c)] = live_[u(row)];
}

// Stage k → k+1 (k ≥ 1), offset-major ("pull by diagonal"): for each speed offset from
// +kMaxSpeedOffset down to −kMaxSpeedOffset, relax every live source speed at once. For a fixed
// target j the sources are then visited in ascending i, so strict-less ties resolve to the
// lowest i, as in the textbook loop.
std::uint32_t PricedPass::sweep(int k) {
  const RouteGrid& g = *grid_;
  const TransitionTable& tab = *table_;
  ensure_priced(k);
  const int cur = k & 1;
  const int nxt = (k + 1) & 1;
  const LiveRange live = live_[u(cur)];
  const int i_max = g.speed_limit_index(k);
  const int j_max = g.speed_limit_index(k + 1);
  const int i_lo = live.lo;
  const int i_hi = live.hi < i_max ? live.hi : i_max;
  double* next_score = score_[u(nxt)].data();
  const int light = g.light_at(k + 1);
  if (i_lo > i_hi || j_max < 0) {
    for (int j = 0; j < kV; ++j) next_score[j] = kInf;
    live_[u(nxt)] = LiveRange{g.nv, -1, 0.0, 0.0};
    store_checkpoint(k + 1);
    return 0;
  }
  const double* score = score_[u(cur)].data();
  const double* time = time_[u(cur)].data();
  double* best = best_.data();
  double* stamp = stamp_.data();
  const int j_first = i_lo - kMaxSpeedOffset > 0 ? i_lo - kMaxSpeedOffset : 0;
  const int j_last = i_hi + kMaxSpeedOffset < j_max ? i_hi + kMaxSpeedOffset : j_max;
  for (int j = j_first; j <= j_last; ++j) {
    best[j] = kInf;
    stamp[j] = 0.0;
  }
  // Time intervals a label may take at point k+1 (one unbounded interval when nothing is
  // checked). Their reach: every label of the row plus any step's duration.
  std::array<double, kMaxIntervals> lo{};
  std::array<double, kMaxIntervals> hi{};
  const bool checked = prices_.check_time || (prices_.check_windows && light >= 0);
  const double reach_lo = live.t_lo;
  const double reach_hi = live.t_hi + 2.0 * g.problem->ds_m / g.dv;
  const int intervals = checked ? allowed_intervals(g, prices_, k + 1, reach_lo, reach_hi, lo, hi) : 1;
  std::uint32_t transitions = 0;
  const double* priced = tab.priced();
  const double* dts = tab.dt();
  for (int slot = kFanWidth - 1; slot >= 0; --slot) {
    const int off = slot - kMaxSpeedOffset;
    const int a = i_lo > tab.lo(slot) ? i_lo : tab.lo(slot);
    int z = i_hi < tab.hi(slot) ? i_hi : tab.hi(slot);
    z = z < j_max - off ? z : j_max - off;
    if (a > z) continue;
    const int n = z - a + 1;
    transitions += static_cast<std::uint32_t>(n);
    const int e = tab.entry(slot, a);
    const double pass = static_cast<double>(kFanWidth - slot);  // 1, 2, … in sweep order
    if (!checked) {
      relax(score + a, priced + e, best + a + off, stamp + a + off, n, pass);
      continue;
    }
    // Δt falls with i (rounding is monotone): every label of the pass lies in
    // [t_low, t_high]. If that is inside one interval, nothing needs checking.
    const double t_high = live.t_hi + dts[e];
    const double t_low = live.t_lo + dts[e + n - 1];
    bool done = false;
    for (int w = 0; w < intervals && !done; ++w) {
      if (t_low >= lo[u(w)] && t_high < hi[u(w)]) {
        relax(score + a, priced + e, best + a + off, stamp + a + off, n, pass);  // inside: unchecked
        done = true;
      }
    }
    for (int w = 0; w < intervals && !done; ++w) {
      relax_window(score + a, time + a, priced + e, dts + e, best + a + off, stamp + a + off, n, pass, lo[u(w)],
                   hi[u(w)]);
    }
  }
  // Winners: recompute the labels with the loop's arithmetic. Only [j_first, j_last] of the
  // next row is written (inf where nothing arrived), the rest is set to inf as well.
  double* next_time = time_[u(nxt)].data();
  double* next_cost = cost_[u(nxt)].data();
  const double* cost = cost_[u(cur)].data();
  const double* costs = tab.cost();
  const int lights_passed = g.segment_of_step(k);  // lights at points ≤ k carry labels
  for (int j = 0; j < j_first; ++j) next_score[j] = kInf;
  for (int j = j_last + 1; j < kV; ++j) next_score[j] = kInf;
  LiveRange next{g.nv, -1, kInf, -kInf};
  const double w_cost = prices_.cost_weight;
  for (int j = j_first; j <= j_last; ++j) {
    if (!(best[j] < kInf)) {
      next_score[j] = kInf;
      continue;
    }
    const int slot = kFanWidth - static_cast<int>(stamp[j]);
    const int i = j - (slot - kMaxSpeedOffset);
    const unsigned e = u(tab.entry(slot, i));
    next_score[j] = score[i] + priced[e];
    const double t = time[i] + dts[e];
    next_time[j] = t;
    next_cost[j] = cost[i] + w_cost * costs[e];
    for (int l = 0; l < lights_passed; ++l) light_time_[u(nxt)][u(l)][u(j)] = light_time_[u(cur)][u(l)][u(i)];
    if (light >= 0) light_time_[u(nxt)][u(light)][u(j)] = t;
    if (recording_) back_[u(k - block_first_)][u(j)] = static_cast<std::uint8_t>(slot);
    if (next.hi < 0) next.lo = j;
    next.hi = j;
    next.t_lo = t < next.t_lo ? t : next.t_lo;
    next.t_hi = t > next.t_hi ? t : next.t_hi;
  }
  if (next.hi < 0) next = LiveRange{g.nv, -1, 0.0, 0.0};
  live_[u(nxt)] = next;
  if (light >= 0 && next.hi >= 0 && next.t_lo < light_row_min_[u(light)]) light_row_min_[u(light)] = next.t_lo;
  store_checkpoint(k + 1);
  return transitions;
}

PassOutcome PricedPass::finish() const {
  const RouteGrid& g = *grid_;
  const int row = g.steps & 1;
  PassOutcome out;
  out.light_row_min = light_row_min_;
  const LiveRange& live = live_[u(row)];
  double best = kInf;
  for (int j = live.lo; j <= live.hi; ++j) {
    if (score_[u(row)][u(j)] < best) {
      best = score_[u(row)][u(j)];
      out.final_j = j;
    }
  }
  if (out.final_j < 0) return out;
  out.found = true;
  out.score = best;
  out.cost = cost_[u(row)][u(out.final_j)];
  out.end_time_s = time_[u(row)][u(out.final_j)];
  for (int l = 0; l < g.light_count; ++l) out.light_time[u(l)] = light_time_[u(row)][u(l)][u(out.final_j)];
  return out;
}

int PricedPass::begin_block(const RouteGrid& grid, TransitionTable& table, const CheckpointBank& bank, int c) {
  grid_ = &grid;
  table_ = &table;
  prices_ = bank.prices;
  bank_ = nullptr;
  priced_segment_ = -1;
  recording_ = true;
  const int first = 1 + c * kCheckpointStride;
  block_first_ = first;
  const int row = first & 1;
  score_[u(row)] = bank.score[u(c)];
  time_[u(row)] = bank.time[u(c)];
  live_[u(row)] = bank.live[u(c)];
  // Costs and light labels are not needed to repeat the decisions (they depend on score, time
  // and the live range only).
  cost_[u(row)].fill(0.0);
  return first;
}

}  // namespace gw::fw

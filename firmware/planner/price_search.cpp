#include "firmware/planner/price_search.hpp"

#include <cmath>

namespace gw::fw {

namespace {
unsigned u(int i) { return static_cast<unsigned>(i); }
// A green window is half-open [g0, g1): the upper target sits this far before g1.
constexpr double kEdgeInside = 1e-6;
// Bracket width (relative to |ν|) below which the bracket straddles a jump of T(ν).
constexpr double kBracketWidth = 2e-3;
// Passes that return a bracket end's path again before the bracket is taken as a jump.
constexpr int kMaxRepeats = 2;
// Multipliers beyond this (cost units per second) mean the edge cannot be reached.
constexpr double kMaxMultiplier = 1e6;
}  // namespace

bool arrivals_feasible(const RouteGrid& g, const PassOutcome& o) {
  if (!o.found) return false;
  for (int l = 0; l < g.light_count; ++l) {
    const double t = o.light_time[u(l)];
    if (!g.light(l).is_green(t) || t < g.t_min_at(g.light_point[u(l)])) return false;
  }
  return true;
}

void PriceSearch::begin(const RouteGrid& grid, const TransitionTable& table, const WindowAssignment* assign,
                        int pass_limit, const PassPrices* start) {
  grid_ = &grid;
  table_ = &table;
  assign_ = assign != nullptr ? *assign : WindowAssignment{};
  pass_limit_ = pass_limit < kMaxPlannerPasses ? pass_limit : kMaxPlannerPasses;
  nu_.fill(0.0);
  tied_.fill(true);
  if (start != nullptr) {
    const int n = grid.light_count;
    for (int s = 0; s < n; ++s) {
      nu_[u(s)] = start->segment[u(s)];
      tied_[u(s)] = start->segment[u(s)] == (s + 1 < n ? start->segment[u(s + 1)] : 0.0);
    }
  }
  multipliers_.fill(0.0);
  tunings_.fill(0);
  side_.fill(EdgeSide::none);
  target_.fill(0.0);
  tune_ = Tuning{};
  released_light_ = -1;
  passes_ = 0;
  set_prices();
}

// Segment prices from the tuned ones: a tied segment takes the price of the segment after it
// (its light's multiplier is 0); the segment after the last light has price 0. The light
// multipliers are the differences ν_ℓ = λ_ℓ − λ_ℓ+1.
void PriceSearch::set_prices() {
  prices_ = PassPrices{};
  prices_.check_time = true;
  const int n = grid_->light_count;
  prices_.segment[u(n)] = 0.0;
  for (int s = n - 1; s >= 0; --s) prices_.segment[u(s)] = tied_[u(s)] ? prices_.segment[u(s + 1)] : nu_[u(s)];
  for (int s = 0; s < n; ++s) multipliers_[u(s)] = prices_.segment[u(s)] - prices_.segment[u(s + 1)];
}

// λ that makes v the cheapest cruise speed: min over v of c(v) + λ·ds/v gives λ = c'(v)·v²/ds.
double PriceSearch::cruise_price(double v) const {
  const RouteGrid& g = *grid_;
  if (g.nv < 4) return 0.0;
  const double x = std::round(v / g.dv);
  const int i = x < 1.0 ? 1 : (x > g.nv - 2 ? g.nv - 2 : static_cast<int>(x));
  if (!table_->valid(i - 1, i - 1) || !table_->valid(i + 1, i + 1)) return 0.0;
  const double slope = (table_->cost_of(i + 1, i + 1) - table_->cost_of(i - 1, i - 1)) / (2.0 * g.dv);
  const double vi = i * g.dv;
  return slope * vi * vi / g.problem->ds_m;
}

bool PriceSearch::uniform_price_for(int l, double& lambda) const {
  if (l < 0 || l >= grid_->light_count || side_[u(l)] == EdgeSide::none) return false;
  const PlanningProblem& p = *grid_->problem;
  const double dt = target_[u(l)] - p.t0_s;
  if (!(dt > 0.0)) return false;
  lambda = cruise_price(grid_->light_point[u(l)] * p.ds_m / dt);
  return std::isfinite(lambda);
}

// Lower bound on the arrival at light l: full acceleration to the top speed from the start,
// and no earlier than a lower edge already targeted at an earlier light plus the stretch
// between them at top speed.
double PriceSearch::earliest_arrival(int l) const {
  const PlanningProblem& p = *grid_->problem;
  const double d = grid_->light_point[u(l)] * p.ds_m;
  const double a = p.a_max_mps2;
  const double v0 = p.v0_mps;
  const double vt = grid_->v_top;
  const double d_acc = (vt * vt - v0 * v0) / (2.0 * a);
  double t = d <= d_acc ? p.t0_s + (std::sqrt(v0 * v0 + 2.0 * a * d) - v0) / a
                        : p.t0_s + (vt - v0) / a + (d - d_acc) / vt;
  for (int e = 0; e < l; ++e) {
    if (side_[u(e)] != EdgeSide::lower) continue;
    const double after = target_[u(e)] + (grid_->light_point[u(l)] - grid_->light_point[u(e)]) * p.ds_m / vt;
    if (after > t) t = after;
  }
  return t;
}

// A lower edge has ν ≤ 0, an upper edge ν ≥ 0 (the sign of a Lagrange multiplier): the price
// of the tuned segment stays on that side of the next segment's price.
double PriceSearch::clamp_sign(double lambda) const {
  const double next = prices_.segment[u(tune_.light + 1)];
  if (tune_.side == EdgeSide::lower && lambda > next) return next;
  if (tune_.side == EdgeSide::upper && lambda < next) return next;
  return lambda;
}

EdgeSide PriceSearch::violation(int l, double t, double& target) const {
  if (assign_.set[u(l)]) {
    if (t < assign_.lo[u(l)]) {
      target = assign_.lo[u(l)];
      return EdgeSide::lower;
    }
    if (t >= assign_.hi[u(l)]) {
      target = assign_.hi[u(l)] - kEdgeInside;
      return EdgeSide::upper;
    }
    return EdgeSide::none;
  }
  const gw::model::SignalTiming& s = grid_->light(l);
  const double t_min = grid_->t_min_at(grid_->light_point[u(l)]);
  if (t < t_min) {
    target = s.next_green_start(t_min);
    return EdgeSide::lower;
  }
  if (s.is_green(t)) return EdgeSide::none;
  const double next_green = s.next_green_start(t);
  const double red_start = t - (s.cycle_time(t) - s.green_s);
  const double early = red_start - kEdgeInside;
  const bool reachable = early >= t_min && early >= earliest_arrival(l);
  if (reachable && t - red_start < next_green - t) {
    target = early;
    return EdgeSide::upper;
  }
  target = next_green;
  return EdgeSide::lower;
}

// A light just released for a wrong-signed multiplier that now misses its green: its target
// is the edge of the window it was reached in before the release, on the side it crossed (the
// nearer edge of the red it now falls in may be cycles away).
EdgeSide PriceSearch::released_violation(int l, double t, EdgeSide side, double& target) const {
  if (assign_.set[u(l)]) return side;
  const gw::model::SignalTiming& s = grid_->light(l);
  const double before = released_outcome_.light_time[u(l)];
  const double t_min = grid_->t_min_at(grid_->light_point[u(l)]);
  if (!s.is_green(before) || before < t_min) return side;
  const double lo = s.cycle_start(before);
  const double hi = lo + s.green_s;
  if (t >= hi) {
    target = hi - kEdgeInside;
    return EdgeSide::upper;
  }
  if (t < lo || t < t_min) {
    target = lo > t_min ? lo : t_min;
    return EdgeSide::lower;
  }
  return side;
}

bool PriceSearch::update(const PassOutcome& o) {
  ++passes_;
  last_infeasible_end_ = false;
  last_feasible_end_ = false;
  restarted_ = false;
  // One pass stays in reserve for the planner's polish with hard windows.
  if (passes_ >= pass_limit_ - 1) {
    if (tune_.light >= 0 && tune_.have_feasible) nu_[u(tune_.light)] = tune_.nu_feasible;
    tune_.light = -1;
    set_prices();
    return false;
  }
  if (!o.found && tune_.light < 0) return false;  // nothing reaches the end within t_max
  if (tune_.light >= 0) return step_tuning(o);
  return choose_next(o);
}

bool PriceSearch::choose_next(const PassOutcome& o) {
  if (!o.found) return false;
  // A multiplier of the wrong sign (a later segment's price passed this one's) means the
  // constraint is not active: release it (tie its segment) and look again.
  for (int l = 0; l < grid_->light_count; ++l) {
    if (tied_[u(l)]) continue;
    const double m = multipliers_[u(l)];
    if ((side_[u(l)] == EdgeSide::lower && m > 0.0) || (side_[u(l)] == EdgeSide::upper && m < 0.0)) {
      if (tunings_[u(l)] >= kMaxRetunes) return false;
      ++tunings_[u(l)];
      // The pass just run is one end of the bracket if the released light next breaks its
      // other edge: every other price stays as it is until then.
      released_light_ = l;
      released_pass_ = passes_;
      released_nu_ = nu_[u(l)];
      released_outcome_ = o;
      tied_[u(l)] = true;
      set_prices();
      return true;
    }
  }
  for (int l = 0; l < grid_->light_count; ++l) {
    double target = 0.0;
    EdgeSide side = violation(l, o.light_time[u(l)], target);
    if (side == EdgeSide::none) continue;
    if (l == released_light_ && passes_ == released_pass_ + 1) side = released_violation(l, o.light_time[u(l)], side, target);
    if (tunings_[u(l)] >= kMaxRetunes) return false;
    start_tuning(l, side, target, o);
    return true;
  }
  // Complementary slackness: a light whose constraint went slack (later tunings moved its
  // arrival away from the edge) while its multiplier is not 0 is tuned back towards its edge
  // (or released).
  for (int l = 0; l < grid_->light_count; ++l) {
    if (tied_[u(l)] || side_[u(l)] == EdgeSide::none || tunings_[u(l)] >= kMaxRetunes) continue;
    const double slack = side_[u(l)] == EdgeSide::lower ? o.light_time[u(l)] - target_[u(l)] : target_[u(l)] - o.light_time[u(l)];
    if (slack <= kSpliceSpan) continue;
    start_tuning(l, side_[u(l)], target_[u(l)], o);
    return true;
  }
  return false;
}

void PriceSearch::start_tuning(int l, EdgeSide side, double target, const PassOutcome& o) {
  ++tunings_[u(l)];
  restarted_ = true;
  tune_ = Tuning{};
  tune_.light = l;
  tune_.side = side;
  tune_.target = target;
  const double t = o.light_time[u(l)];
  const double f = t - target;
  if (tied_[u(l)]) {
    nu_[u(l)] = prices_.segment[u(l)];
    tied_[u(l)] = false;
  }
  const double nu = nu_[u(l)];
  const bool seeded = released_light_ == l && passes_ == released_pass_ + 1;
  released_light_ = -1;
  if (is_feasible_side(f)) {
    tune_.have_feasible = true;
    tune_.nu_feasible = nu;
    tune_.f_feasible = f;
    at_feasible_ = o;
    last_feasible_end_ = o.found;
  } else {
    tune_.have_infeasible = true;
    tune_.nu_infeasible = nu;
    tune_.f_infeasible = f;
    last_infeasible_end_ = o.found;
  }
  tune_.prev_nu = nu;
  tune_.prev_f = f;
  tune_.nu_start = nu;
  tune_.t_start = t;
  const double f_released = released_outcome_.light_time[u(l)] - target;
  if (seeded && !tune_.have_feasible && is_feasible_side(f_released)) {
    // Released by a wrong-signed multiplier, and now past its other edge: the price it had
    // before the release is the feasible end, so the bracket is complete from the start.
    tune_.have_feasible = true;
    tune_.nu_feasible = released_nu_;
    tune_.f_feasible = f_released;
    at_feasible_ = released_outcome_;
    tune_.nu_start = released_nu_;
    tune_.t_start = released_outcome_.light_time[u(l)];
    const double next = nu - f * (released_nu_ - nu) / (f_released - f);
    nu_[u(l)] = clamp_sign(next);
    tune_.step = nu_[u(l)] - nu;
    tune_.iterations = 0;
    set_prices();
    return;
  }
  // First step from the cruise-price relation: the average speed to the light moves from its
  // present value to the one that arrives on target.
  // The stretch whose speed the price moves: back to the last light with its own price.
  const PlanningProblem& p = *grid_->problem;
  double d = grid_->light_point[u(l)] * p.ds_m;
  double t_base = p.t0_s;
  for (int e = l - 1; e >= 0; --e) {
    if (tied_[u(e)]) continue;
    d = (grid_->light_point[u(l)] - grid_->light_point[u(e)]) * p.ds_m;
    t_base = o.light_time[u(e)];
    break;
  }
  const double v_now = d / (t - t_base);
  const double v_goal = d / (target - t_base);
  double step = cruise_price(v_goal) - cruise_price(v_now);
  const double dir = f > 0.0 ? 1.0 : -1.0;  // T falls as ν rises
  if (!(step * dir > 0.0) || !std::isfinite(step)) step = dir * 0.1 * (1.0 + std::fabs(nu));
  nu_[u(l)] = clamp_sign(nu + step);
  tune_.step = nu_[u(l)] - nu;
  tune_.iterations = 0;
  set_prices();
}

bool PriceSearch::step_tuning(const PassOutcome& o) {
  Tuning& tn = tune_;
  const int l = tn.light;
  const double nu = nu_[u(l)];
  ++tn.iterations;
  double f_now = 0.0;
  if (o.found) {
    const double f = o.light_time[u(l)] - tn.target;
    f_now = f;
    const double same = 1e-9 * (1.0 + std::fabs(f));
    if ((tn.have_feasible && std::fabs(f - tn.f_feasible) <= same) ||
        (tn.have_infeasible && std::fabs(f - tn.f_infeasible) <= same)) {
      ++tn.repeats;  // the same path again: the bracket sits on a jump of T(ν)
    }
    if (is_feasible_side(f)) {
      tn.have_feasible = true;
      tn.nu_feasible = nu;
      tn.f_feasible = f;
      // Illinois: the end not replaced is retained once more, and its residual halved.
      tn.scale_infeasible = tn.last_kept > 0 ? 0.5 * tn.scale_infeasible : 1.0;
      tn.scale_feasible = 1.0;
      tn.last_kept = 1;
      at_feasible_ = o;
      last_feasible_end_ = true;
    } else {
      tn.have_infeasible = true;
      tn.nu_infeasible = nu;
      tn.f_infeasible = f;
      tn.scale_feasible = tn.last_kept < 0 ? 0.5 * tn.scale_feasible : 1.0;
      tn.scale_infeasible = 1.0;
      tn.last_kept = -1;
      last_infeasible_end_ = true;
    }
  }
  const bool close = tn.have_feasible && std::fabs(tn.f_feasible) <= kArrivalTolerance;
  // Both ends within kSpliceSpan of each other: the planner's splice of the two closes the
  // rest (dp_planner.hpp), so narrowing further would only spend passes.
  const bool spliceable = tn.have_feasible && tn.have_infeasible && std::fabs(tn.f_feasible - tn.f_infeasible) <= kSpliceSpan;
  // A bracket this narrow in ν that still spans more than the tolerance in T straddles a jump
  // of T(ν): no multiplier reaches the edge (a duality gap), and the splice closes it.
  const bool jump = tn.have_feasible && tn.have_infeasible &&
                    (std::fabs(tn.nu_feasible - tn.nu_infeasible) <= kBracketWidth * (std::fabs(nu) + 1e-3) ||
                     tn.repeats >= kMaxRepeats);
  bool lost = std::fabs(nu) > kMaxMultiplier || !o.found;
  if (close || spliceable || jump || (tn.iterations >= kMaxTuneIterations && tn.have_feasible) ||
      (lost && tn.have_feasible)) {
    nu_[u(l)] = tn.nu_feasible;
    side_[u(l)] = tn.side;
    target_[u(l)] = tn.target;
    tn.light = -1;
    set_prices();
    // T(ν) jumped over the whole green window: the two ends are left to the planner's splice.
    double unused = 0.0;
    if (jump && violation(l, at_feasible_.light_time[u(l)], unused) != EdgeSide::none) return false;
    return choose_next(at_feasible_);
  }
  if (!tn.have_feasible && tn.iterations >= kMaxTuneIterations) lost = true;
  if (lost) {
    // The edge cannot be reached (e.g. the end of a green the vehicle cannot make): aim at the
    // next green instead, from the multipliers before this tuning.
    if (tn.side == EdgeSide::upper && !tn.tried_other_side && !assign_.set[u(l)]) {
      const gw::model::SignalTiming& s = grid_->light(l);
      const double target = s.next_green_start(tn.target + 2.0 * kEdgeInside);
      nu_[u(l)] = tn.nu_start;
      PassOutcome from = o;
      from.light_time[u(l)] = tn.t_start;
      start_tuning(l, EdgeSide::lower, target, from);
      tune_.tried_other_side = true;
      return true;
    }
    return false;
  }
  double next = 0.0;
  const double goal = tn.side == EdgeSide::lower ? 0.5 * kArrivalTolerance : -0.5 * kArrivalTolerance;
  if (tn.have_feasible && tn.have_infeasible) {
    // Illinois regula falsi on f(ν) − goal, with the retained end's residual halved each time
    // the same end is replaced again.
    const double fa = tn.scale_infeasible * (tn.f_infeasible - goal);
    const double fb = tn.scale_feasible * (tn.f_feasible - goal);
    next = tn.nu_feasible - fb * (tn.nu_feasible - tn.nu_infeasible) / (fb - fa);
    const double lo = tn.nu_feasible < tn.nu_infeasible ? tn.nu_feasible : tn.nu_infeasible;
    const double hi = tn.nu_feasible < tn.nu_infeasible ? tn.nu_infeasible : tn.nu_feasible;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
  } else {
    // One side only: secant through the last two points of this side towards the goal,
    // between 1.5 and 4 times the last step; doubling if the secant points the wrong way.
    const double last_step = nu - tn.prev_nu;
    double step = 2.0 * last_step;
    if (o.found && f_now != tn.prev_f && last_step != 0.0) {
      const double secant = (goal - f_now) * last_step / (f_now - tn.prev_f);
      const double ratio = secant / last_step;
      if (ratio > 0.0) step = last_step * (ratio < 0.05 ? 0.05 : (ratio > 4.0 ? 4.0 : ratio));
    }
    if (last_step == 0.0) step = tn.step;
    next = nu + step;
  }
  tn.prev_nu = nu;
  tn.prev_f = f_now;
  next = clamp_sign(next);
  if (next == nu) {
    // Clamped at the next segment's price from the feasible side: the constraint is inactive.
    if (tn.have_feasible) {
      tied_[u(l)] = tn.nu_feasible == prices_.segment[u(l + 1)];
      nu_[u(l)] = tn.nu_feasible;
      side_[u(l)] = tn.side;
      target_[u(l)] = tn.target;
      tn.light = -1;
      set_prices();
      return choose_next(at_feasible_);
    }
    return false;
  }
  nu_[u(l)] = next;
  set_prices();
  return true;
}

}  // namespace gw::fw

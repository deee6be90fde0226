// Maximisation of the Lagrangian dual of the arrival-time constraints for fixed green windows
// (dual_bound.hpp has the relaxation and its weak duality), one priced pass at a time.
//
// For windows [a_ℓ, b_ℓ) of the first `fixed` lights and multipliers ν (ν_end ≥ 0 prices t_max),
//   L(ν) = score of the pure priced pass at the segment prices λ_s = ν_end + Σ_{s ≤ ℓ < fixed} ν_ℓ
//          + Σ_ℓ (ν_ℓ·t0 − h_ℓ(ν_ℓ)) + ν_end·(t0 − t_max),   h_ℓ(ν) = ν·b_ℓ if ν > 0, ν·a_ℓ else.
// L is concave and piecewise linear. The ascent runs sweeps over a fixed set of directions:
// each ν_c alone, each segment price alone (ν_s up and ν_s−1 down by the same amount, so
// coupled lights move together) and the subgradient. Each direction is a 1-D maximisation:
// bracketing by doubling steps, then the intersections of the tangents at the bracket ends.
// L is not smooth, so the coordinates alone can stop at a kink that another direction climbs.
//
// The caller runs the passes: prices() is the next pass to run, update() takes its outcome
// (the same pull interface as PriceSearch), so the ECU planner can slice the passes and the
// host bound can run them at once. Fixed memory, no heap.
#pragma once

#include <array>

#include "firmware/planner/planner_config.hpp"
#include "firmware/planner/priced_pass.hpp"
#include "firmware/planner/route_grid.hpp"

namespace gw::fw {

// A green window a light must be reached in: [a, b).
struct ArrivalWindow {
  double a = 0.0;
  double b = 0.0;
};

// ν per light (position order), and ν_end (the t_max multiplier) at index kMaxLights.
using DualMultipliers = std::array<double, kMaxLights + 1>;
inline constexpr int kDualEnd = kMaxLights;

class DualAscent {
 public:
  // windows: the first `fixed` lights' windows (position order); start: the first point;
  // the ascent ends once L reaches stop_at or after max_passes passes.
  void begin(const RouteGrid& grid, const ArrivalWindow* windows, int fixed, const DualMultipliers& start,
             double stop_at, int max_passes);
  // The pure priced pass (no label checks) to run next.
  const PassPrices& prices() const { return prices_; }
  // Takes the outcome of the pass run with prices(); false when the ascent is over.
  bool update(const PassOutcome& o);
  // The best point so far, its value and its pass outcome.
  const DualMultipliers& best_nu() const { return nu_; }
  double best_value() const { return best_; }
  const PassOutcome& best_outcome() const { return best_o_; }
  int passes() const { return passes_; }
  // Whether L reached stop_at.
  bool reached_stop() const { return best_ >= stop_at_; }
  // Segment prices of multipliers x (the passes of this ascent use them).
  PassPrices prices_of(const DualMultipliers& x) const;

 private:
  enum class Phase : unsigned char { start, bracket, tangent, line_done, done };

  double value_of(const DualMultipliers& x, const PassOutcome& o) const;
  double slope(const DualMultipliers& x, const DualMultipliers& d, const PassOutcome& o) const;
  int direction_count() const { return 2 * fixed_ + 2; }
  DualMultipliers direction(int index) const;
  // A direction whose retry along −d is tried when +d does not climb (not the subgradient).
  bool retried(int index) const { return index < 2 * fixed_ + 1; }
  void begin_sweep();
  void begin_line(const DualMultipliers& d);
  // Runs the control flow up to the next pass (true, prices() set) or the end (false).
  bool advance();
  bool propose(double s);
  void take(double val, const PassOutcome& o);

  const RouteGrid* grid_ = nullptr;
  std::array<ArrivalWindow, kMaxLights> windows_{};
  int fixed_ = 0;
  double stop_at_ = 0.0;
  int max_passes_ = 0;
  int passes_ = 0;
  PassPrices prices_{};
  Phase phase_ = Phase::done;

  DualMultipliers nu_{};
  double best_ = 0.0;
  PassOutcome best_o_{};
  int sweep_ = 0;
  int dir_ = 0;
  bool negated_ = false;  // the current line runs along −direction(dir_)
  bool sweep_moved_ = false;

  // The current line search along d_ from origin_.
  DualMultipliers d_{};
  DualMultipliers origin_{};
  DualMultipliers trial_{};
  double s_max_ = 0.0;
  double step_ = 0.0;
  double trial_s_ = 0.0;
  bool clipped_ = false;
  double lo_s_ = 0.0;
  double lo_val_ = 0.0;
  double lo_g_ = 0.0;
  double hi_s_ = 0.0;
  double hi_val_ = 0.0;
  double hi_g_ = 0.0;
  int iterations_ = 0;
  bool line_moved_ = false;
};

}  // namespace gw::fw

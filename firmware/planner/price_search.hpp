// The time prices of the planner's forward passes, adapted to the instance (Lagrangian
// relaxation of the arrival-time constraints of eq. 6).
//
// Each light ℓ on the route must be reached in a green window (shrunk by the margin) and no
// earlier than t_min at its point. Its multiplier ν_ℓ prices the arrival time T_ℓ; since
// T_ℓ = t0 + Σ_{k < p_ℓ} Δt_k, the pass sees the price λ_s = Σ_{ℓ ≥ s} ν_ℓ on segment s (the
// steps between light s − 1 and light s). ν_ℓ < 0 rewards time before the light (the plan
// slows to wait for a later green), ν_ℓ > 0 charges it (the plan hurries to catch a green).
// The search tunes segment prices λ_ℓ rather than ν_ℓ: λ_ℓ moves mostly the time spent
// between light ℓ − 1 and light ℓ, so tuning the lights in route order decouples them (a
// later light's tuning leaves the earlier arrivals nearly where they are); ν_ℓ = λ_ℓ − λ_ℓ+1.
//
// The search, after a pass with ν = 0 (the unconstrained optimum):
//  1. The first light whose arrival breaks its constraint is tuned. Its target is the nearer
//     edge of the red it falls in: the end of the green before (if the vehicle can make it,
//     by a kinematic bound) or the start of the next green (always reachable by waiting).
//  2. ν_ℓ is found by bracketing and Illinois regula falsi on T_ℓ(ν_ℓ) − target (T_ℓ falls as
//     ν_ℓ rises), until the arrival is on the feasible side within kArrivalTolerance of the
//     edge: then complementary slackness holds up to ν_ℓ·tolerance, and the path is optimal up
//     to that amount for its windows (weak duality; dual_bound.hpp certifies it). T(ν) is a
//     step function; where it jumps over the edge no multiplier reaches it, and a bracket
//     whose ends arrive within kSpliceSpan of each other ends the tuning: the planner splices
//     the two ends (dp_planner.hpp).
//  3. Repeat with the passes' new arrivals (Gauss–Seidel over the lights), until every light
//     is satisfied or kMaxPlannerPasses passes were run. A light whose multiplier took the
//     wrong sign (a later light's tuning passed its price) is released first; if it then
//     misses its green, it is tuned to the edge of the window it was in before, with its old
//     price as the bracket's feasible end. A light whose constraint went slack with ν ≠ 0 is
//     re-tuned towards its edge (at most kMaxRetunes times).
// The planner keeps the cheapest pass whose path satisfies every constraint, and the last
// infeasible end of the final bracket (the near-miss), which it splices with the feasible end
// where T(ν) jumps over the edge (dp_planner.hpp).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/planner/priced_pass.hpp"

namespace gw::fw {

// An arrival this close to its window edge (on the feasible side) ends the tuning of a light.
inline constexpr double kArrivalTolerance = 0.02;  // s
// A bracket whose two arrivals are this close ends the tuning: the planner splices its ends.
inline constexpr double kSpliceSpan = 2.0;  // s
// Iterations of the bracket search per tuning, and tunings per light.
inline constexpr int kMaxTuneIterations = 10;
inline constexpr int kMaxRetunes = 3;

enum class EdgeSide : std::uint8_t { none = 0, lower = 1, upper = 2 };

// Green windows imposed on some lights (position order): a light with `set` must be reached in
// [lo, hi), and its tuning aims at that window's edges instead of the nearer edge of the red
// the arrival falls in. The planner's window rounds (dp_planner.hpp) use it to try the
// combinations the free search does not reach.
struct WindowAssignment {
  std::array<bool, kMaxLights> set{};
  std::array<double, kMaxLights> lo{};
  std::array<double, kMaxLights> hi{};
};

// Whether an outcome's path meets every arrival constraint: each light in green, at or after
// its point's t_min (t_max and the per-point t_min are checked in the pass itself).
bool arrivals_feasible(const RouteGrid& g, const PassOutcome& o);

class PriceSearch {
 public:
  // assign (may be null): windows imposed on some lights. pass_limit: passes of this search.
  // start (may be null): segment prices to begin from (e.g. a dual optimum) instead of 0; a
  // light whose segment price equals the next one's starts tied (multiplier 0).
  void begin(const RouteGrid& grid, const TransitionTable& table, const WindowAssignment* assign = nullptr,
             int pass_limit = kMaxPlannerPasses, const PassPrices* start = nullptr);
  // Prices for the next pass.
  const PassPrices& prices() const { return prices_; }
  // Takes the outcome of the pass run with prices(). Returns false when no further pass is
  // needed (or allowed); prices() then holds the multipliers the search ended with.
  bool update(const PassOutcome& o);
  const std::array<double, kMaxLights>& multipliers() const { return multipliers_; }
  // After update(): the outcome just taken became the infeasible end of the light being tuned
  // (the near-miss the planner splices with the feasible end), or a new tuning started (an
  // older near-miss no longer applies).
  bool took_infeasible_end() const { return last_infeasible_end_; }
  // ... or its other end (on the constraint's side of the edge; it may still miss the green).
  bool took_feasible_end() const { return last_feasible_end_; }
  bool restarted() const { return restarted_; }
  // The uniform price (the same λ on every segment) whose cheapest cruise speed reaches light l
  // at the window edge the search last tuned it to; false if light l was never tuned.
  bool uniform_price_for(int l, double& lambda) const;
  int passes() const { return passes_; }

 private:
  struct Tuning {
    int light = -1;
    EdgeSide side = EdgeSide::none;
    double target = 0.0;
    bool have_feasible = false;
    bool have_infeasible = false;
    double nu_feasible = 0.0;
    double f_feasible = 0.0;  // T − target at nu_feasible
    double nu_infeasible = 0.0;
    double f_infeasible = 0.0;
    double step = 0.0;  // the first step of ν
    double prev_nu = 0.0;  // the previous point of the tuning (one-sided secant)
    double prev_f = 0.0;
    double nu_start = 0.0;  // ν and arrival when the tuning started
    double t_start = 0.0;
    int last_kept = 0;  // Illinois: which end was replaced last (−1 infeasible, +1 feasible)
    double scale_feasible = 1.0;  // Illinois residual scales of the two ends
    double scale_infeasible = 1.0;
    int iterations = 0;
    int repeats = 0;  // passes that returned a bracket end's path again
    bool tried_other_side = false;
  };

  void set_prices();
  // The constraint of light l broken by arrival t: its target edge and side (none if met).
  EdgeSide violation(int l, double t, double& target) const;
  EdgeSide released_violation(int l, double t, EdgeSide side, double& target) const;
  bool choose_next(const PassOutcome& o);
  void start_tuning(int l, EdgeSide side, double target, const PassOutcome& o);
  bool step_tuning(const PassOutcome& o);
  double cruise_price(double v) const;
  double clamp_sign(double nu) const;
  double earliest_arrival(int l) const;
  bool is_feasible_side(double f) const { return tune_.side == EdgeSide::lower ? f >= 0.0 : f <= 0.0; }

  const RouteGrid* grid_ = nullptr;
  const TransitionTable* table_ = nullptr;
  PassPrices prices_{};
  WindowAssignment assign_{};
  int pass_limit_ = kMaxPlannerPasses;
  // The tuned price of segment ℓ (the steps before light ℓ, after light ℓ − 1), unless tied:
  // then its price is the next segment's and light ℓ's multiplier is 0.
  std::array<double, kMaxLights> nu_{};
  std::array<bool, kMaxLights> tied_{};
  std::array<double, kMaxLights> multipliers_{};
  std::array<int, kMaxLights> tunings_{};
  std::array<EdgeSide, kMaxLights> side_{};  // the edge each light was last tuned to
  std::array<double, kMaxLights> target_{};
  Tuning tune_{};
  PassOutcome at_feasible_{};  // outcome of the pass at tune_.nu_feasible
  // The light last released for a wrong-signed multiplier, its price and the pass before.
  int released_light_ = -1;
  int released_pass_ = 0;
  double released_nu_ = 0.0;
  PassOutcome released_outcome_{};
  int passes_ = 0;
  bool last_infeasible_end_ = false;
  bool last_feasible_end_ = false;
  bool restarted_ = false;
};

}  // namespace gw::fw

// One forward pass of the time-priced DP over (point k, grid speed v) — the workhorse of both
// the planner (dp_planner.hpp) and its certified lower bound (dual_bound.hpp).
//
// The score of a path is Σ_k [w·c(v_k, v_k+1) + λ_seg(k)·Δt_k]: the step cost of eq. (6) plus
// a time price that is constant on each route segment between lights (Lagrange multipliers of
// the arrival-time constraints, price_search.hpp). With the prices fixed, this is a plain 2-D
// Bellman recursion and the minimum score over all grid paths is exact. Each state also
// carries its best path's labels: cost, time, and the arrival time at every light passed.
//
// Modes:
//  - pure (no checks): the exact minimum of the priced relaxation; used for the bound.
//  - check_time: a transition whose time label leaves [t_min,k, t_max − rest at top speed]
//    is dropped (t_min at a light's point only with check_windows: otherwise the price search
//    handles it as part of that light's constraint) (the label is exact for the kept path, but the merge keeps one path per state,
//    so a checked pass is a heuristic: it can miss a feasible path a merge discarded).
//  - check_windows: at a light's point, a transition that arrives outside a green window is
//    dropped (same caveat).
//
// The pass runs one stage per call (the planner's work unit). It can store its rows every
// kCheckpointStride points into a CheckpointBank, and recompute a block from a checkpoint while
// recording back-pointers (the back-track; same arithmetic, so the same decisions).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/planner/planner_config.hpp"
#include "firmware/planner/route_grid.hpp"
#include "firmware/planner/transition_table.hpp"

namespace gw::fw {

struct PassPrices {
  std::array<double, kMaxLights + 1> segment{};  // λ of segment s (s lights at points ≤ k)
  double cost_weight = 1.0;                      // 0 with λ = 1: the minimum-time pass
  bool check_time = false;
  bool check_windows = false;
};

struct LiveRange {
  int lo = 0;  // first and last speed with a finite score
  int hi = -1;
  double t_lo = 0.0;  // range of their time labels
  double t_hi = 0.0;
};

// The rows of a pass at points 1, 1 + B, 1 + 2B, … (B = kCheckpointStride).
struct CheckpointBank {
  std::array<std::array<double, kMaxVelocityPoints>, kMaxCheckpoints> score{};
  std::array<std::array<double, kMaxVelocityPoints>, kMaxCheckpoints> time{};
  std::array<LiveRange, kMaxCheckpoints> live{};
  PassPrices prices{};
  int final_j = -1;
};

struct PassOutcome {
  bool found = false;  // some state at the route end has a finite score
  int final_j = -1;
  double score = 0.0;
  double cost = 0.0;  // Σ w·c of the best path
  double end_time_s = 0.0;
  std::array<double, kMaxLights> light_time{};  // its arrival at each light (position order)
  // Earliest label over all states at each light's point (with cost_weight 0, λ = 1: the
  // exact minimum arrival time over every grid path).
  std::array<double, kMaxLights> light_row_min{};
};

class PricedPass {
 public:
  // Starts a pass; `bank` (may be null) receives the checkpoints.
  void begin(const RouteGrid& grid, TransitionTable& table, const PassPrices& prices, CheckpointBank* bank);
  // Runs stage k (point k → k+1); stages 0 … steps − 1 in order. Returns the transitions evaluated.
  std::uint32_t stage(int k);
  // After the last stage: the best final state and its labels.
  PassOutcome finish() const;

  // Back-track support: restores the rows of checkpoint c from `bank` and returns the first
  // point of its block; stage(k) for the block's stages, in order, then records back-pointers.
  int begin_block(const RouteGrid& grid, TransitionTable& table, const CheckpointBank& bank, int c);
  // Predecessor speed of speed j at point k + 1, for k inside the block just recomputed.
  int back(int k, int j) const {
    return j - (back_[static_cast<unsigned>(k - block_first_)][static_cast<unsigned>(j)] - kMaxSpeedOffset);
  }

 private:
  void first_stage();
  std::uint32_t sweep(int k);
  void ensure_priced(int k);
  void store_checkpoint(int point);
  void scan_live(int row);

  const RouteGrid* grid_ = nullptr;
  TransitionTable* table_ = nullptr;
  PassPrices prices_{};
  CheckpointBank* bank_ = nullptr;
  int priced_segment_ = -1;
  bool recording_ = false;
  int block_first_ = 0;

  std::array<std::array<double, kMaxVelocityPoints>, 2> score_{};
  std::array<std::array<double, kMaxVelocityPoints>, 2> time_{};
  std::array<std::array<double, kMaxVelocityPoints>, 2> cost_{};
  std::array<std::array<std::array<double, kMaxVelocityPoints>, kMaxLights>, 2> light_time_{};
  std::array<LiveRange, 2> live_{};
  std::array<double, kMaxLights> light_row_min_{};
  // Scratch of one stage: best score per target speed and the pass stamp of its winner.
  alignas(16) std::array<double, kMaxVelocityPoints> best_{};
  alignas(16) std::array<double, kMaxVelocityPoints> stamp_{};
  // Back-pointers of the block being recomputed: speed offset + kMaxSpeedOffset per state.
  std::array<std::array<std::uint8_t, kMaxVelocityPoints>, kCheckpointStride> back_{};
};

}  // namespace gw::fw

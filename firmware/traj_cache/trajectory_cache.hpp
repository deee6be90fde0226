// Fixed-slot cache of trajectory tables (docs/spec.md §3.1), keyed by the planning inputs. LRU reuse;
// a SPaT change invalidates the slots planned under another SPaT; hits, misses, evictions and
// invalidations are counted. Run by the 100 ms planning task; no heap.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/planner/planning_problem.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"

namespace gw::fw {

struct PlanKey {
  std::uint64_t inputs = 0;  // FNV-1a 64 over vehicle, route, SPaT, weights, grid, start, departure bucket
  std::uint64_t spat = 0;    // FNV-1a 64 over the lights' position, green, red, offset
  bool operator==(const PlanKey& o) const { return inputs == o.inputs && spat == o.spat; }
};

// FNV-1a 64 (Fowler–Noll–Vo; offset basis 0xcbf29ce484222325, prime 0x100000001b3), fed field
// by field (never struct bytes, whose padding is indeterminate). The departure time enters as
// ⌊t0 / departure_bucket_s⌋, start position and speed quantised to 1 mm and 1 mm/s.
PlanKey make_plan_key(const PlanningProblem& p, double departure_bucket_s);
std::uint64_t spat_hash(const PlanningProblem& p);

struct CacheCounters {
  std::uint32_t hits = 0;
  std::uint32_t misses = 0;
  std::uint32_t evictions = 0;
  std::uint32_t invalidations = 0;  // slots dropped by invalidate_spat / invalidate_all
};

inline constexpr int kCacheSlots = 4;

class TrajectoryCache {
 public:
  // The table cached under `key` (and marks it most recently used), or nullptr.
  const TrajectoryTable* find(const PlanKey& key);
  // The slot to fill for `key`: its own slot if cached, else a free one, else the least
  // recently used (an eviction). The returned table is cleared and marked most recent.
  TrajectoryTable* insert(const PlanKey& key);
  // Drops every slot planned under a SPaT other than current_spat; returns how many.
  int invalidate_spat(std::uint64_t current_spat);
  int invalidate_all();

  const CacheCounters& counters() const { return counters_; }
  int occupied() const;

 private:
  struct Slot {
    bool valid = false;
    PlanKey key{};
    std::uint32_t last_use = 0;
    TrajectoryTable table{};
  };
  std::array<Slot, kCacheSlots> slots_{};
  std::uint32_t clock_ = 0;
  CacheCounters counters_{};
};

inline constexpr std::size_t kTrajectoryCacheRamBudget = 96U * 1024U;
static_assert(sizeof(TrajectoryCache) <= kTrajectoryCacheRamBudget, "trajectory cache exceeds its RAM budget");

}  // namespace gw::fw

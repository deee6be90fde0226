// Leader mode: track the DP reference (paper §3.1) read from the trajectory cache at the
// vehicle's current position. The cache (another module) hands over one plain sample.
//
// Law (feed-forward plus feedback on the speed and the schedule error):
//     u = a* + k_v·(v* − v) + k_s·v*·(t_now − t*)
// The DP plan is distance-based: at this position the vehicle should be at time t* with speed
// v*. Being late (t_now > t*) means being v*·(t_now − t*) metres behind the planned position,
// so the last term is a position feedback that speeds the vehicle up when behind schedule.
// Linearised along the plan (δv = v − v*, δs ≈ −v*·δt, driveline lag neglected):
//     δv̈ + k_v·δv̇ + k_s·δv = 0  →  ω_n = √k_s,  ζ = k_v / (2·√k_s).
// Defaults k_v = 1.0 /s, k_s = 0.25 /s²: ω_n = 0.5 rad/s, ζ = 1 (critically damped, well
// below the driveline bandwidth 1/τ = 10 rad/s). Scaling by v* keeps ζ independent of speed
// and makes the time term vanish at standstill, where a time error cannot be made up.
// The schedule term is limited to ±max_schedule_accel so that a large delay (e.g. after a
// hand-over) is made up gently; the total is saturated to the vehicle limits (no state, so
// no windup).
#pragma once

#include <cstddef>

namespace gw::fw {

// One DP reference sample at the vehicle's position (from the trajectory cache).
struct TrackerReference {
  double speed_mps = 0.0;   // v*
  double time_s = 0.0;      // t*: planned arrival time at this position
  double accel_mps2 = 0.0;  // a*
};

struct TrackerParams {
  double k_v = 1.0;                  // [1/s]  speed error gain
  double k_s = 0.25;                 // [1/s²] schedule (position-equivalent) gain
  double max_schedule_accel = 1.0;   // [m/s²] bound of the k_s term
  double accel_min_mps2 = -4.0;
  double accel_max_mps2 = 4.0;
};

struct TrackerOutput {
  double command_mps2 = 0.0;
  double speed_error_mps = 0.0;   // v* − v
  double schedule_error_s = 0.0;  // t_now − t* (> 0: behind schedule)
  bool saturated = false;
};

class TrajectoryTracker {
 public:
  explicit TrajectoryTracker(const TrackerParams& params) : params_(params) {}
  TrackerOutput step(const TrackerReference& ref, double speed_mps, double now_s) const;
  const TrackerParams& params() const { return params_; }

 private:
  TrackerParams params_;
};

inline constexpr std::size_t kTrajectoryTrackerBudgetBytes = 64;
static_assert(sizeof(TrajectoryTracker) <= kTrajectoryTrackerBudgetBytes,
              "TrajectoryTracker exceeds its RAM budget");

}  // namespace gw::fw

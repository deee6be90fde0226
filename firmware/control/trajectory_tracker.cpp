// Leader trajectory tracking: see trajectory_tracker.hpp for the law and its gains.
#include "firmware/control/trajectory_tracker.hpp"

#include <algorithm>

namespace gw::fw {

TrackerOutput TrajectoryTracker::step(const TrackerReference& ref, double speed_mps,
                                      double now_s) const {
  const TrackerParams& p = params_;
  TrackerOutput out{};
  out.speed_error_mps = ref.speed_mps - speed_mps;
  out.schedule_error_s = now_s - ref.time_s;
  const double schedule = std::clamp(p.k_s * ref.speed_mps * out.schedule_error_s,
                                     -p.max_schedule_accel, p.max_schedule_accel);
  const double u_free = ref.accel_mps2 + p.k_v * out.speed_error_mps + schedule;
  out.command_mps2 = std::clamp(u_free, p.accel_min_mps2, p.accel_max_mps2);
  out.saturated = (out.command_mps2 != u_free);
  return out;
}

}  // namespace gw::fw

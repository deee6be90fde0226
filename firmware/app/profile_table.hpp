// MotionProfile (doubles, what the strategy computes with) from a TrajectoryTable (fixed
// point, what the cache stores and ISO-TP carries). A successor always works from the table,
// in process or over the bus, so both see exactly the same numbers.
#pragma once

#include "firmware/strategy/motion_profile.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"

namespace gw::fw {

inline void profile_from_table(const TrajectoryTable& table, MotionProfile& out) {
  out.origin = ProfileOrigin::planned;
  out.point_count = table.count();
  out.s0_m = table.s0_m();
  out.ds_m = table.ds_m();
  for (int k = 0; k < table.count(); ++k) {
    const auto u = static_cast<unsigned>(k);
    out.v_mps[u] = table.v_at(k);
    out.t_s[u] = table.t_at(k);
    out.a_mps2[u] = table.a_at(k);
  }
}

}  // namespace gw::fw

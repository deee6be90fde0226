// MotionProfile (what EcuApp plans and predicts, doubles) ⇄ TrajectoryTable (fixed point,
// what ISO-TP carries between ECUs; firmware/traj_cache/trajectory_table.hpp). The table
// quantises v to 1 mm/s, t to 1 ms and a to 1 mm/s², so a round trip is exact to those
// resolutions, not bit-exact.
//
// The table's status byte carries the PlanStatus of a planned profile; a predicted (follower)
// profile is sent with status kNone (0). The receiver rebuilds the origin from it.
#pragma once

#include <cstdint>

#include "firmware/planner/plan_result.hpp"
#include "firmware/strategy/motion_profile.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"

namespace gw::fw {

// `status`: the PlanStatus to record for a planned profile (ignored for predicted ones).
TableError table_from_profile(const MotionProfile& p, PlanStatus status, TrajectoryTable& out);
// kEmpty if the table holds fewer than 2 points (nothing a follower could predict on).
TableError profile_from_table(const TrajectoryTable& t, MotionProfile& out);

}  // namespace gw::fw

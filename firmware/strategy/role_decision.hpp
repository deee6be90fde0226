// Paper §3.3: does a follower stay a follower, or become a new leader?
//   Condition 1: following, it reaches every light in green.
//   Condition 2: following, its average motor efficiency Avg(η_tr) ≥ threshold.
// The decision keeps the numbers behind it so that it can be logged and reported.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/model/signal_timing.hpp"
#include "firmware/planner/planner_config.hpp"
#include "firmware/strategy/follower_prediction.hpp"

namespace gw::fw {

// How the vehicle drives (its own plan, or tracking its predecessor) and why it leads. The host
// reports both in summary.json, from the same enums.
enum class DriveMode : std::uint8_t { follower = 0, leader = 1 };
enum class RoleReason : std::uint8_t { initial = 0, condition1 = 1, condition2 = 2, none = 3 };

struct RoleDecision {
  bool leader = false;
  RoleReason reason = RoleReason::none;
  bool condition1_ok = true;
  bool condition2_ok = true;
  int first_red_light = -1;  // index of the first light reached in red (Condition 1)
  std::array<double, kMaxLights> arrival_s{};
  std::array<bool, kMaxLights> arrival_green{};
  int light_count = 0;
  double avg_motor_eff = 0.0;
  double threshold = 0.0;
  bool prediction_finished = true;
};

// Condition 1 is checked first (it is the safety-relevant one); the reason names the first
// failing condition. A prediction that does not reach the route end fails Condition 1.
RoleDecision decide_role(const Prediction& p, const RouteLights& lights, double min_avg_motor_eff);

}  // namespace gw::fw

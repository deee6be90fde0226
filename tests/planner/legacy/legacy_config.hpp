// Capacities of the time-price-class DP planner that the firmware used before its Lagrangian
// planner. Kept host-side only, so that planner_bench measures the old and the new planner in
// the same run; see firmware/planner/README.md ("Old planner").
#pragma once

#include <array>
#include <cstddef>

#include "firmware/planner/planner_config.hpp"

namespace gw::fw::legacy {

using gw::fw::kMaxLights;
using gw::fw::kMaxSteps;
using gw::fw::kMaxVelocityPoints;
inline constexpr int kTimeClasses = 8;
inline constexpr int kMaxSpeedOffset = 31;
inline constexpr int kFanWidth = 2 * kMaxSpeedOffset + 1;
inline constexpr std::array<double, kTimeClasses> kClassSpeedFactors = {1.0, 0.55, 0.67, 0.78, 0.89, 1.12, 1.3, 1.6};
inline constexpr int kStates = kMaxVelocityPoints * kTimeClasses;

}  // namespace gw::fw::legacy

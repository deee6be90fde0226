// Compile-time capacities of the DP planner (issue 3). The ECU holds one DpPlanner as a static
// object, so every array below is sized here and the total is checked against kPlannerRamBudget.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gw::fw {

// 2500 m paper route at ds = 1 m, plus the queue of 20 vehicles behind s = 0 (≈ 20·8.5 m).
inline constexpr int kMaxSteps = 2700;
// Speed grid 0 .. v_max at ≥ 0.1 m/s: 60 km/h = 16.67 m/s → 167 points; 176 leaves room for
// 63 km/h limits at 0.1 m/s (or coarser grids with higher limits).
inline constexpr int kMaxVelocityPoints = 176;
// Time classes per speed state: the arrival time of each state's best path is carried as a
// label, and states are split into this many classes of delay behind the earliest possible
// arrival (see dp_planner.hpp, "Time handling").
inline constexpr int kTimeClasses = 8;
inline constexpr int kMaxLights = 8;
inline constexpr int kMaxSpeedZones = 8;
// Back-pointers store the predecessor's speed as a signed offset in 6 bits (−32 … 31) and the
// class step in 2 bits, so one step may change speed by at most 31 grid points:
// √(2·|a|·ds)/dv ≤ 31 (light car, a = 4 m/s², ds = 1 m, dv = 0.1 m/s: 28.3).
inline constexpr int kMaxSpeedOffset = 31;
inline constexpr int kFanWidth = 2 * kMaxSpeedOffset + 1;
inline constexpr int kMaxClassStep = 3;

inline constexpr int kStates = kMaxVelocityPoints * kTimeClasses;

// RAM budget of the planner workspace (static object in the ECU image).
inline constexpr std::size_t kPlannerRamBudget = std::size_t{4} * 1024U * 1024U;

}  // namespace gw::fw

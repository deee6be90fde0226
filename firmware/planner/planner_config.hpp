// Compile-time capacities of the DP planner (issue 3). The ECU holds one DpPlanner as a static
// object, so every array below is sized here and the total is checked against kPlannerRamBudget.
#pragma once

#include <cstddef>
#include <array>
#include <cstdint>

namespace gw::fw {

// 2500 m paper route at ds = 1 m, plus the queue of 20 vehicles behind s = 0 (≈ 20·8.5 m).
inline constexpr int kMaxSteps = 2700;
// Speed grid 0 .. v_max at ≥ 0.1 m/s: 60 km/h = 16.67 m/s → 167 points; 176 leaves room for
// 63 km/h limits at 0.1 m/s (or coarser grids with higher limits).
inline constexpr int kMaxVelocityPoints = 176;
// Time-price classes per speed state (see dp_planner.hpp, "Time handling"): class c compares
// paths by cost + λ_c·t; class 0 has λ = 0. The arrival time rides along as a label.
inline constexpr int kTimeClasses = 8;
inline constexpr int kMaxLights = 8;
inline constexpr int kMaxSpeedZones = 8;
// Back-pointers store the predecessor's speed as an offset + 31 in one byte (the class only
// changes at light points, which keep the predecessor's class separately), so one step may
// change speed by at most 31 grid points:
// √(2·|a|·ds)/dv ≤ 31 (light car, a = 4 m/s², ds = 1 m, dv = 0.1 m/s: 28.3).
inline constexpr int kMaxSpeedOffset = 31;
inline constexpr int kFanWidth = 2 * kMaxSpeedOffset + 1;
// Speed of the class lineages relative to the unconstrained best cruise speed v* (class 0):
// class c gets the time price λ_c that makes factor_c·v* the best cruise speed (dp_planner.cpp).
inline constexpr std::array<double, kTimeClasses> kClassSpeedFactors = {1.0, 0.55, 0.67, 0.78, 0.89, 1.12, 1.3, 1.6};
// Work unit of advance(): one (stage, class) sweep is at most kMaxVelocityPoints·kFanWidth
// transitions; at light stages a unit also feeds every class (×kTimeClasses). The number the
// ECU should pass per 10 ms period is kPlannerUnitsPerSlice (measured in planner_bench and
// documented in firmware/planner/README.md).
inline constexpr int kPlannerUnitsPerSlice = 100;

inline constexpr int kStates = kMaxVelocityPoints * kTimeClasses;

// RAM budget of the planner workspace (static object in the ECU image).
inline constexpr std::size_t kPlannerRamBudget = std::size_t{4} * 1024U * 1024U;

}  // namespace gw::fw

// Compile-time capacities of the DP planner. The ECU holds one DpPlanner as a static object, so
// every array below is sized here and the total is checked against kPlannerRamBudget.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gw::fw {

// 2500 m paper route at ds = 1 m, plus the queue of 20 vehicles behind s = 0 (≈ 20·8.5 m).
inline constexpr int kMaxSteps = 2700;
// Speed grid 0 .. v_max at ≥ 0.1 m/s: 60 km/h = 16.67 m/s → 167 points; 176 leaves room for
// 63 km/h limits at 0.1 m/s (or coarser grids with higher limits).
inline constexpr int kMaxVelocityPoints = 176;
inline constexpr int kMaxLights = 8;
inline constexpr int kMaxSpeedZones = 8;
// One step may change speed by at most kMaxSpeedOffset grid points:
// √(2·|a|·ds)/dv ≤ 31 (light car, a = 4 m/s², ds = 1 m, dv = 0.1 m/s: 28.3).
inline constexpr int kMaxSpeedOffset = 31;
inline constexpr int kFanWidth = 2 * kMaxSpeedOffset + 1;
// Valid (from, to) speed pairs of one step, stored compactly per speed offset
// (transition_table.hpp). The light car at dv = 0.1 m/s, ds = 1 m, |a| ≤ 4 m/s² has 2 214.
inline constexpr int kMaxTransitions = 4096;
// Back-pointers are kept for one block of kCheckpointStride stages at a time: the forward pass
// stores its rows every kCheckpointStride stages, and the back-track recomputes each block from
// its checkpoint (Hirschberg-style; dp_planner.hpp "Memory").
inline constexpr int kCheckpointStride = 128;
inline constexpr int kMaxCheckpoints = kMaxSteps / kCheckpointStride + 2;
// Forward passes of one solve: the price search (price_search.hpp) stops at this many.
inline constexpr int kMaxPlannerPasses = 24;
// A search that needed more passes than this (coupled lights, a jump it could not bracket)
// is followed by polish passes with the windows as hard label checks (dp_planner.hpp). On the
// bench's instances they lower two gaps from 133 % and 21 % to 20 % and 3 %, and cost one pass
// plus one per tuned light; a search that ends sooner has met its edges and is not polished.
inline constexpr int kPolishAfterPasses = 12;
// Window rounds (dp_planner.hpp): after a free search that needed more than
// kPolishAfterPasses passes or found no feasible plan, one more search per light and
// direction with that light's green window moved one cycle later or earlier (the lights
// before it held in the windows the first plan used), each of at most kRoundPasses passes.
// A round whose plan is cheaper than all before becomes the centre of the next rounds (a
// descent over the window combinations), until kMaxSolvePasses passes of the whole solve.
inline constexpr int kRoundPasses = 16;
inline constexpr int kMaxSolvePasses = 160;
// The dual round (dp_planner.hpp), last in every solve with lights: at most this many pure
// passes of the dual ascent over the kept plan's windows, then kDualCandidates passes with
// hard windows. 128 leaves generated instances 24 and 43 short of the dual optimum (12.9 %,
// 6.4 %); 256 reaches it (8.7 %, 3.4 %).
inline constexpr int kDualRoundPasses = 256;
// Dual ascent passes per window neighbour screened after an unproven dual round
// (dp_planner.hpp): enough to see whether a neighbour's dual falls clearly below the plan.
inline constexpr int kScreenPasses = 32;
// The dual round stops once the dual value is within this fraction of the kept plan's
// route-dependent cost (the plan is then proven that close to optimal for its windows).
inline constexpr double kDualRoundTolerance = 0.01;
// Work unit of advance(): one stage of one forward pass (≤ kMaxTransitions transitions), one
// transition-table row, a price update, one block of the back-track, or 256 points of the cost
// evaluation. The number the ECU passes per 10 ms period is kPlannerUnitsPerSlice (measured in
// planner_bench and documented in firmware/planner/README.md).
inline constexpr int kPlannerUnitsPerSlice = 100;

// RAM budget of the planner workspace (static object in the ECU image): 512 KiB, the SRAM of
// the smaller automotive MCUs this firmware targets (NXP S32K3, STM32H7, RH850).
inline constexpr std::size_t kPlannerRamBudget = std::size_t{512} * 1024U;

}  // namespace gw::fw

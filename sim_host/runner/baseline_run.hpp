// The "no planner" reference run: every vehicle drives a simple speed profile — accelerate at a
// comfortable rate to v_des, keep at least the CACC spacing r + h·v to its predecessor — and
// ignores the lights. Labelled as such wherever it prints.
#pragma once

#include "sim_host/results/run_result.hpp"
#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

inline constexpr double kBaselineAccelMps2 = 1.0;     // comfortable launch acceleration
inline constexpr double kBaselineSpeedGainPerS = 0.5;  // P gain on speed error [1/s]
inline constexpr double kBaselineGapGainPerS = 0.4;    // P gain turning gap error into speed [1/s]

RunResult run_baseline(const Scenario& s, double horizon_s);

}  // namespace gw::sim

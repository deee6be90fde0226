// The conventional baseline: the scenario's platoon on the same SUMO corridor, driven by
// SUMO's own car-following models instead of the ECUs — no planner, no eco-driving. The
// first vehicle is a Krauss driver at the speed limit; every follower is SUMO's CACC model
// (carFollowModel="CACC", Milanés & Shladover 2014 / Xiao et al. 2017 as SUMO implements it),
// which falls back to its ACC mode behind a vehicle that is not CACC (the Krauss leader).
// Both stop for red lights as SUMO's drivers do. Energy is greenwave's energy model (paper
// eq. 1–4, firmware/model/) on SUMO's trajectories, exactly as the SUMO plant computes it, and
// the metrics (travel time, stops, red crossings, max |a|, gaps) are the World's, so the
// result is a RunResult like any run's (docs/sumo.md, "Baseline").
#pragma once

#include <string>

#include "sim_host/results/run_result.hpp"
#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

// Krauss leader: SUMO's default reaction time τ and no dawdling (σ = 0, a deterministic
// driver), speed factor 1 (exactly the lane's limit, which is the scenario's speed limit).
inline constexpr double kBaselineKraussTauS = 1.0;
inline constexpr double kBaselineKraussSigma = 0.0;
// CACC followers: SUMO's default gains (speedControlGainCACC −0.4, gapClosingControlGainGap
// 0.005, gapClosingControlGainGapDot 0.05, gapControlGainGap 0.45, gapControlGainGapDot
// 0.0125, collisionAvoidanceGainGap 0.45, collisionAvoidanceGainGapDot 0.05); the desired
// time gap (tau, and headwayTimeACC for the ACC mode behind the leader) is the scenario's
// CACC headway h and minGap its standstill distance r, the spacing policy of greenwave's own
// followers.

struct SumoBaselineOptions {
  std::string work_dir;  // the generated corridor, the vehicle types, SUMO's log
};

// Throws SumoError (sim_host/world/sumo_plant.hpp) when SUMO cannot be started or driven.
RunResult run_sumo_baseline(const Scenario& s, const SumoBaselineOptions& o);

}  // namespace gw::sim

// The conventional baseline: the scenario's platoon on the same SUMO corridor, driven by
// SUMO's own car-following models instead of the ECUs — no planner, no eco-driving. The
// first vehicle is a Krauss driver at the speed limit; every follower is SUMO's CACC model
// (carFollowModel="CACC", Milanés & Shladover 2014 / Xiao et al. 2017 as SUMO implements it),
// which falls back to its ACC mode behind a vehicle that is not CACC (the Krauss leader).
// Both stop for red lights as SUMO's drivers do; the corridor's signals end each green with a
// yellow (SUMO's default, sumo_yellow.hpp), so that they can. Energy is greenwave's energy
// model (paper eq. 1–4, firmware/model/) on SUMO's trajectories, exactly as the SUMO plant
// computes it, and the metrics (travel time, stops, red crossings, max |a|, gaps) are the
// World's, so the result is a RunResult like any run's (docs/sumo.md, "Baseline").
#pragma once

#include <optional>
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

// A step's acceleration counts as beyond its class's limits when it exceeds them by more than
// this: SUMO's speeds are doubles, and a step at exactly decel reads decel to ~1e-12 m/s².
inline constexpr double kBaselineLimitToleranceMps2 = 1e-3;

struct SumoBaselineOptions {
  std::string work_dir;  // the generated corridor, the vehicle types, SUMO's log
  // The corridor's yellow, the last yellow_s of every green; unset: SUMO's default at the
  // speed limit (sumo_yellow.hpp). 0 gives the paper's lights as they are, without one.
  std::optional<double> yellow_s = std::nullopt;
};

// The yellow a baseline with these options gives its corridor.
double baseline_yellow_s(const Scenario& s, const SumoBaselineOptions& o);

// Throws SumoError (sim_host/world/sumo_plant.hpp) when SUMO cannot be started or driven, or
// the yellow does not fit into a light's green (yellow_refusal).
// Each vehicle's note (VehicleResult::note) names what SUMO did beyond its driver's limits:
// an emergency stop SUMO enforced (a speed drop to 0 within one step, which shows as a huge
// max |a|) and braking harder than the class's deceleration (SUMO's emergency braking, up to
// emergencyDecel), with the times.
RunResult run_sumo_baseline(const Scenario& s, const SumoBaselineOptions& o);

}  // namespace gw::sim

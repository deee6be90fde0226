// The Eco-CACC platoon in one process: one EcuApp per vehicle (the firmware, unchanged)
// stepped in lockstep against the host plant. Planning runs first, in platoon order, each ECU
// receiving its predecessor's profile; then all vehicles are released at t = 0.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "firmware/app/ecu_app.hpp"
#include "sim_host/results/run_result.hpp"
#include "sim_host/scenario/scenario.hpp"
#include "sim_host/world/plant.hpp"

namespace gw::sim {

// DP work units handed to an ECU per planning call: the slice the ECU runs per 10 ms period
// (firmware/planner/planner_config.hpp).
inline constexpr int kPlanWorkUnitsPerCall = gw::fw::kPlannerUnitsPerSlice;

struct PlatoonPlan {
  std::vector<std::unique_ptr<gw::fw::EcuApp>> ecus;
  std::vector<std::string> decisions;  // one line per vehicle, with the numbers behind it
};

// Creates the ECUs and runs the strategy's planning pass. Throws std::runtime_error if an ECU
// cannot produce a profile.
PlatoonPlan plan_platoon(const Scenario& s);

// Full run: plan, release, simulate until every vehicle has crossed the route end (or t_max).
// `plant` null = the built-in plant (sim_host/world).
RunResult run_platoon(const Scenario& s, std::unique_ptr<Plant> plant = nullptr);

// Human-readable decision line for vehicle index0 (used by every transport).
std::string describe_decision(const Scenario& s, int index0, const gw::fw::EcuApp& ecu);

}  // namespace gw::sim

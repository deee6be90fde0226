// The platoon-aware leader plan's rounds (docs/platoon_leader.md) for ECUs in one process,
// without frames: what the bus carries (tables through the fixed-point TrajectoryTable, round
// headers forward, reports back hop by hop, commits forward) handed from EcuApp to EcuApp in
// the same order. Used by the frameless run (`--bus direct`) and the tests; the bus runs use
// the ECU nodes' frames (firmware/ecu_node/ecu_node_platoon.cpp).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "firmware/app/ecu_app.hpp"

namespace gw::sim {

// Runs planning to the end for ECUs initialised in platoon order (ecus[0] the initial leader).
// Returns an empty string, or what stalled (an ECU without a profile when nothing moves).
std::string run_platoon_rounds(std::vector<std::unique_ptr<gw::fw::EcuApp>>& ecus, int work_units);

}  // namespace gw::sim

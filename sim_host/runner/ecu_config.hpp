// Builds an ECU's calibration from a scenario and its place in the platoon — what a real ECU
// would have flashed. Shared by the in-process run and the ECU process.
#pragma once

#include "firmware/app/ecu_calibration.hpp"
#include "firmware/ecu_node/ecu_node.hpp"
#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

// index0: 0-based position in the platoon.
gw::fw::EcuCalibration make_ecu_calibration(const Scenario& s, int index0);

// The node options of vehicle index0's ECU image (beacon rate, SecOC keys, plan transport):
// the same for a greenwave-ecu process, an in-process node and the target image's
// calibration sector. deterministic: 0 in the host-clock measurement fields on the bus.
gw::fw::EcuNodeOptions make_ecu_node_options(const Scenario& s, int index0, bool deterministic);

}  // namespace gw::sim

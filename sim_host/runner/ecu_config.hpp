// Builds an ECU's calibration from a scenario and its place in the platoon — what a real ECU
// would have flashed. Shared by the in-process run and the ECU process.
#pragma once

#include "firmware/app/ecu_calibration.hpp"
#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

// index0: 0-based position in the platoon.
gw::fw::EcuCalibration make_ecu_calibration(const Scenario& s, int index0);

}  // namespace gw::sim

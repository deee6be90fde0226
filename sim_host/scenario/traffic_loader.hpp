// [traffic] of a scenario file (traffic.hpp): parsed and checked against the rest of the
// scenario; every problem throws ScenarioError naming the file, line and key.
#pragma once

#include "sim_host/scenario/scenario.hpp"
#include "sim_host/scenario/toml_reader.hpp"

namespace gw::sim {

// Reads root's [traffic] table into s.traffic (s's route, lights and platoon already read).
void read_traffic(const TomlTableReader& root, Scenario& s);

}  // namespace gw::sim

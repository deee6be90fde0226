// `greenwave run --plant builtin|sumo|traci:HOST:PORT` and its SUMO options: checked against
// the rest of the run's options, and turned into the World's plant.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "sim_host/cli/run_command.hpp"
#include "sim_host/scenario/scenario.hpp"
#include "sim_host/world/plant.hpp"

namespace gw::sim {

// "" when the plant options fit together and with the controller and transport, else the
// message (exit 2).
std::string validate_plant_options(const RunOptions& o);

// "" when the scenario's [traffic] fits the run, else the message (exit 2): traffic needs the
// generated corridor of --plant sumo (embedded or sumo-gui), not the built-in plant, a TraCI
// server or --sumo-cfg.
std::string validate_traffic(const RunOptions& o, const Scenario& s);

// The plant factory of a run: null for the built-in plant; else one that starts (or connects
// to) SUMO and throws SumoError when it cannot. `s` must outlive it.
std::function<std::unique_ptr<Plant>()> plant_factory(const RunOptions& o, const Scenario& s);

}  // namespace gw::sim

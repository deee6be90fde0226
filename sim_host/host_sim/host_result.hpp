// Turns what the host measured (the World's plant and metrics) and what the ECUs said about
// themselves on the bus (EcuStatus) into the transport-independent RunResult. Roles come
// from the bus only, so a process run and an in-process run describe them identically.
#pragma once

#include <string>
#include <vector>

#include "sim_host/host_sim/host_config.hpp"
#include "sim_host/results/run_result.hpp"
#include "sim_host/scenario/scenario.hpp"
#include "sim_host/world/world.hpp"

namespace gw::sim {

inline constexpr const char* kBusController = "Eco-CACC ECUs on the bus (DP leaders, PID-CACC followers)";

// Fills r.scenario, route, lights, controller and r.vehicles (series and simulated_s are the
// caller's).
void build_run_result(const Scenario& s, const World& world, const std::vector<EcuReport>& ecus, RunResult& r);

// "vehicle 12: NEW LEADER (condition 1) — EcuStatus at release: Mode DpTracking, …".
std::string describe_bus_decision(const EcuReport& e);
// The ECU's own statement of its decision (describe_decision, with the numbers behind it)
// followed by what the host read from its EcuStatus: "<ecu_line> | EcuStatus at release: …".
// ecu_line "" (an attached ECU the host cannot ask) leaves bus_line as it is.
std::string with_ecu_decision(const std::string& ecu_line, const std::string& bus_line);

}  // namespace gw::sim

#include "sim_host/host_sim/host_result.hpp"

#include <fmt/format.h>

#include "can_dbc/greenwave_dbc.hpp"

namespace gw::sim {

namespace {

const char* mode_name(int mode) { return dbc::to_string(static_cast<dbc::Mode>(mode)); }

gw::fw::RoleReason reason_of(const EcuReport& e) {
  if (!e.leader) return gw::fw::RoleReason::none;
  if (e.node == 1) return gw::fw::RoleReason::initial;
  if (e.condition1) return gw::fw::RoleReason::condition1;
  if (e.condition2) return gw::fw::RoleReason::condition2;
  return gw::fw::RoleReason::initial;
}

}  // namespace

std::string describe_bus_decision(const EcuReport& e) {
  const gw::fw::RoleReason why = reason_of(e);
  const std::string verdict = !e.leader ? "follower"
                              : why == gw::fw::RoleReason::initial
                                  ? "leader (initial)"
                                  : fmt::format("NEW LEADER ({})", why == gw::fw::RoleReason::condition1 ? "condition 1"
                                                                                                     : "condition 2");
  return fmt::format("vehicle {}: {} — EcuStatus at release: Mode {}, Condition1 {}, Condition2 {}", e.node, verdict,
                     e.ready ? mode_name(e.modes.empty() ? e.mode : e.modes.front().mode) : "never ready", e.condition1 ? "Met" : "NotMet",
                     e.condition2 ? "Met" : "NotMet");
}

std::string with_ecu_decision(const std::string& ecu_line, const std::string& bus_line) {
  if (ecu_line.empty()) return bus_line;
  const auto at = bus_line.find("EcuStatus at release");
  return at == std::string::npos ? ecu_line : ecu_line + " | " + bus_line.substr(at);
}

void build_run_result(const Scenario& s, const World& world, const std::vector<EcuReport>& ecus, RunResult& r) {
  r.scenario = s.name;
  r.route_length_m = s.route.length_m;
  r.lights = s.lights;
  r.controller = kBusController;
  r.vehicles.clear();
  for (std::size_t i = 0; i < world.size(); ++i) {
    const EcuReport& e = ecus[i];
    VehicleResult v;
    v.index = static_cast<int>(i) + 1;
    v.vehicle_class = s.classes[static_cast<std::size_t>(s.platoon[i])].name;
    v.role = e.leader ? gw::fw::DriveMode::leader : gw::fw::DriveMode::follower;
    v.reason = reason_of(e);
    v.follows = e.leader ? 0 : v.index - 1;
    v.decision = describe_bus_decision(e);
    world.finish(i, v);
    r.vehicles.push_back(v);
  }
}

}  // namespace gw::sim

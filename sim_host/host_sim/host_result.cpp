#include "sim_host/host_sim/host_result.hpp"

#include <fmt/format.h>

#include "can_dbc/greenwave_dbc.hpp"

namespace gw::sim {

namespace {

const char* mode_name(int mode) { return dbc::to_string(static_cast<dbc::EcuStatusMode>(mode)); }

LeaderReason reason_of(const EcuReport& e) {
  if (!e.leader) return LeaderReason::none;
  if (e.node == 1) return LeaderReason::initial;
  if (e.condition1) return LeaderReason::condition1;
  if (e.condition2) return LeaderReason::condition2;
  return LeaderReason::initial;
}

}  // namespace

std::string describe_bus_decision(const EcuReport& e) {
  const LeaderReason why = reason_of(e);
  const std::string verdict = !e.leader ? "follower"
                              : why == LeaderReason::initial
                                  ? "leader (initial)"
                                  : fmt::format("NEW LEADER ({})", why == LeaderReason::condition1 ? "condition 1"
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
    v.role = e.leader ? Role::leader : Role::follower;
    v.reason = reason_of(e);
    v.follows = e.leader ? 0 : v.index - 1;
    v.decision = describe_bus_decision(e);
    world.finish(i, v);
    r.vehicles.push_back(v);
  }
}

}  // namespace gw::sim

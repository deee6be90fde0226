// bus_report.json: what write_bus_report (bus_run.hpp) writes of a bus run's outcome — the
// transport and clock, ticks and wall time, release jitter, each ECU as the host saw it and
// its own statistics, E2E and SecOC rejections, restarts, stalls and the run phase's cost.
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "can_dbc/greenwave_dbc.hpp"
#include "sim_host/bus_run/bus_run.hpp"
#include "sim_host/results/histogram_json.hpp"

namespace gw::sim {

namespace {

nlohmann::json e2e_rejected_json(const BusRunOutcome& r) {
  const auto& h = r.host;
  return {{"by_host", {{"bad_crc", h.host_e2e_bad_crc}, {"bad_sequence", h.host_e2e_bad_sequence}}},
          {"by_ecus", r.ecu_e2e_known ? nlohmann::json{{"bad_crc", r.ecu_e2e_bad_crc},
                                                       {"bad_sequence", r.ecu_e2e_bad_sequence},
                                                       {"secoc", r.ecu_secoc_rejected}}
                                      : nlohmann::json()}};
}

// The control path end to end, host clock (sim_host/host_sim/command_latency.hpp).
nlohmann::json command_latency_json(const HostOutcome& h) {
  auto lat = percentiles_us(h.command_latency);
  lat["by_node"] = nlohmann::json::array();
  for (std::size_t k = 0; k < h.command_latency_by_node.size(); ++k) {
    const auto& x = h.command_latency_by_node[k];
    lat["by_node"].push_back({{"node", k + 1},
                              {"p50", x.percentile(0.5) / 1e3},
                              {"p99", x.percentile(0.99) / 1e3},
                              {"max", x.max() / 1e3}});
  }
  return lat;
}

nlohmann::json restarts_json(const HostOutcome& h) {
  auto rs = nlohmann::json::array();
  for (const auto& x : h.restarts)
    rs.push_back({{"node", x.node}, {"t_s", x.t_s},
                  {"mode_before", dbc::to_string(static_cast<dbc::Mode>(x.mode_before))},
                  {"first_status_t_s", x.first_status_t_s}, {"controlled_t_s", x.controlled_t_s},
                  {"plan_t_s", x.plan_t_s}});
  return rs;
}

nlohmann::json stalls_json(const HostOutcome& h) {
  auto ss = nlohmann::json::array();
  for (const auto& x : h.stalls)
    ss.push_back({{"node", x.node}, {"t_s", x.t_s}, {"ms", x.ms}, {"stopped_ms", x.stopped_ms},
                  {"resumed_t_s", x.resumed_t_s}, {"back_t_s", x.back_t_s}, {"missed_ticks", x.missed_ticks}});
  return ss;
}

// Per ECU: what the host saw of it (EcuStatus, modes) and its own statistics (ecu_timing).
nlohmann::json ecus_json(const BusRunOutcome& r) {
  auto es = nlohmann::json::array();
  for (const auto& e : r.host.ecus) {
    const auto idx = static_cast<std::size_t>(e.node - 1);
    auto modes = nlohmann::json::array();
    for (const auto& m : e.modes) modes.push_back({{"t_s", m.t_s}, {"mode", dbc::to_string(static_cast<dbc::Mode>(m.mode))}});
    es.push_back({{"node", e.node}, {"ready", e.ready}, {"leader", e.leader}, {"deadline_misses", e.deadline_misses},
                  {"overruns", e.overruns}, {"max_exec_us", e.max_exec_us}, {"e2e_errors", e.e2e_errors},
                  {"rx_drops", e.rx_drops}, {"task_load_pct", e.task_load_pct}, {"modes", modes},
                  {"modes_not_logged", e.modes_not_logged},
                  {"command_lost_ticks", e.command_lost_ticks},
                  {"timing", idx < r.ecu_timing.size() ? r.ecu_timing[idx] : nlohmann::json()}});
  }
  return es;
}

}  // namespace

void write_bus_report(const BusRunOutcome& r, const BusRunOptions& o, const std::string& path) {
  const auto& h = r.host;
  nlohmann::json j;
  j["transport"] = r.transport;
  j["clock"] = to_string(o.host.clock);
  j["ok"] = r.exit_code == 0;
  j["error"] = r.error;
  auto& fs = j["failed_nodes"] = nlohmann::json::array();
  for (const auto& f : h.failures) fs.push_back({{"node", f.node}, {"why", f.why}});
  j["hold_ticks"] = h.hold_ticks;
  j["run_ticks"] = h.run_ticks;
  j["simulated_s"] = h.result.simulated_s;
  j["wall_s"] = h.wall_s;
  j["planning_wall_s"] = h.planning_wall_s;
  const double run_wall = h.wall_s - h.planning_wall_s;
  j["real_time_factor"] = run_wall > 0.0 ? h.result.simulated_s / run_wall : 0.0;
  j["v2v"] = {{"latency_s", o.host.v2v.latency_s}, {"jitter_s", o.host.v2v.jitter_s}, {"loss", o.host.v2v.loss},
              {"seed", o.host.v2v.seed}, {"sent", h.v2v_sent}, {"lost", h.v2v_lost}, {"delivered", h.v2v_delivered}};
  j["isotp_frames_relayed"] = h.isotp_relayed;
  j["host_rx_drops"] = h.host_rx_drops;
  j["e2e_rejected"] = e2e_rejected_json(r);
  if (!r.faults.is_null()) j["faults"] = r.faults;
  j["traces"] = o.traces;
  j["run_phase"] = r.run_phase;
  j["latency"]["vehicle_state_to_speed_command_us"] = command_latency_json(h);
  j["restarts"] = restarts_json(h);
  j["stalls"] = stalls_json(h);
  if (o.host.clock == ClockMode::realtime)
    j["release"] = {{"ticks", h.release.ticks},         {"max_late_us", h.release.max_late_us},
                    {"mean_late_us", h.release.mean_late_us}, {"late_over_1ms", h.release.late_over_1ms},
                    {"host_overruns", h.release.overruns}, {"sched_policy", h.release.sched_policy}};
  j["ecus"] = ecus_json(r);
  std::ofstream f(path);
  f << j.dump(2) << "\n";
  f.flush();
  if (!f) throw std::runtime_error(fmt::format("{}: write failed: {}", path, std::strerror(errno)));
}

}  // namespace gw::sim

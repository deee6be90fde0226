#include "sim_host/bus_run/ecu_reports.hpp"

#include <cstdint>
#include <fstream>

#include <nlohmann/json.hpp>

#include "sim_host/ecu_main/ecu_stats_json.hpp"
#include "sim_host/host_sim/host_result.hpp"
#include "sim_host/runner/platoon_run.hpp"

namespace gw::sim {

namespace {

// A spawned ECU's --stats-json file, its decision taken out (it goes to summary.json, with the
// vehicle); null when the ECU was killed before writing it, or wrote half of one.
nlohmann::json read_stats_file(const std::string& path, std::string& decision) {
  nlohmann::json t;
  std::ifstream in(path);
  if (in) t = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (t.is_discarded()) t = nlohmann::json();
  if (t.is_object() && t.contains("decision")) {
    decision = t["decision"].get<std::string>();
    t.erase("decision");
  }
  return t;
}

}  // namespace

void collect_ecu_reports(BusRunOutcome& r, const Scenario& s,
                         const std::vector<std::unique_ptr<gw::fw::EcuNode>>& nodes,
                         const std::vector<std::string>& stats_files) {
  const std::size_t n = s.platoon.size();
  r.ecu_timing.assign(n, nlohmann::json());
  auto& vehicles = r.host.result.vehicles;
  for (std::size_t k = 0; k < n; ++k) {
    auto& t = r.ecu_timing[k];
    std::string decision;
    if (k < nodes.size()) {
      t = ecu_stats_json(*nodes[k], 0);
      if (nodes[k]->ready()) decision = describe_decision(s, static_cast<int>(k), nodes[k]->app());
    } else if (k < stats_files.size()) {
      t = read_stats_file(stats_files[k], decision);
    }
    if (k < vehicles.size()) vehicles[k].decision = with_ecu_decision(decision, vehicles[k].decision);
  }
}

void sum_ecu_rejections(BusRunOutcome& r) {
  r.ecu_e2e_known = true;
  for (const auto& t : r.ecu_timing) {
    if (!t.is_object() || !t.contains("counters") || !t["counters"].contains("rx_drops_by_reason")) {
      r.ecu_e2e_known = false;
      continue;
    }
    const auto& d = t["counters"]["rx_drops_by_reason"];
    r.ecu_e2e_bad_crc += d.value("bad_crc", std::uint64_t{0});
    r.ecu_e2e_bad_sequence += d.value("bad_sequence", std::uint64_t{0});
    if (t.contains("secoc"))
      for (const char* k : {"mac_fail_spat", "mac_fail_beacon", "replay_spat", "replay_beacon", "unpaired", "malformed"})
        r.ecu_secoc_rejected += t["secoc"].value(k, std::uint64_t{0});
  }
}

}  // namespace gw::sim

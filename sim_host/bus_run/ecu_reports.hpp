// What the ECUs of a bus run report about themselves at the end, put into its outcome: each
// ECU's task statistics and role decision, and the frames their E2E and SecOC checks rejected.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "firmware/ecu_node/ecu_node.hpp"
#include "sim_host/bus_run/bus_run.hpp"

namespace gw::sim {

// Each ECU's own statistics (r.ecu_timing) and its role decision with the numbers behind it
// (the in-process run's describe_decision text, into r.host.result.vehicles): in-process nodes
// (`nodes`, one per vehicle) are asked directly; spawned processes wrote both at exit to their
// --stats-json file (`stats_files`, one per vehicle). With neither (attached ECUs) there is
// nothing to ask and the host's EcuStatus reading stays.
void collect_ecu_reports(BusRunOutcome& r, const Scenario& s,
                         const std::vector<std::unique_ptr<gw::fw::EcuNode>>& nodes,
                         const std::vector<std::string>& stats_files);

// Adds up the E2E and SecOC rejections in r.ecu_timing (rx_drops_by_reason, secoc) into r;
// r.ecu_e2e_known is false when an ECU's statistics are missing.
void sum_ecu_rejections(BusRunOutcome& r);

}  // namespace gw::sim

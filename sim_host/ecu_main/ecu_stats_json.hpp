// An ECU's task statistics and counters as JSON, for `greenwave-ecu --stats-json` and the
// per-ECU "timing" of bus_report.json (one schema whether the ECU ran in a process or in the
// host's process). Times in µs, host clock (CLOCK_MONOTONIC_RAW exec, scheduler-base jitter).
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

#include "firmware/ecu_node/ecu_node.hpp"

namespace gw::sim {

// {"tasks": {"control": {...}, "planning": {...}, "dp_slice": {...}}, "counters": {...},
//  "skipped_releases": N}; per task: count, exec_us {min, mean, max}, budget_us, overruns,
// deadline_misses {total, late_start, long_execution, input_late}, jitter_us {mean, max}.
nlohmann::json ecu_stats_json(const gw::fw::EcuNode& node, std::uint64_t skipped_releases);

}  // namespace gw::sim

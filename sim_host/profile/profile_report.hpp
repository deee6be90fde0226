// `greenwave profile RUN_DIR`: one table for all the ECUs of a bus run, one line per task —
// exec p50 / p99 / max (all releases, and not preempted), instructions per release (when
// RUN_DIR/instructions.json was made by tools/callgrind_tasks.sh), budget and overruns (the
// code's own / preempted), deadline misses by cause, stack high-water mark against its
// budget, static RAM (sizeof; by firmware folder when RUN_DIR/static_ram.json was made by
// tools/static_ram.py), heap allocations after init —
// and a PASS/FAIL line against the task table (firmware/scheduler/task_table.hpp).
// Input: RUN_DIR/ecu/gwKK.json, written by each greenwave-ecu (--stats-json). Output: the
// table on `out`, RUN_DIR/profile.json.
#pragma once

#include <ostream>
#include <string>

namespace gw::sim {

// Returns 0 on PASS, 1 on FAIL, 2 when RUN_DIR holds no readable ECU statistics (the message
// names the file).
int profile_command(const std::string& run_dir, std::ostream& out, std::ostream& err);

}  // namespace gw::sim

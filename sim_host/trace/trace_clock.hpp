// The time base of the host's candump logs, written beside them as <dir>/clock.json.
// Lockstep: a log timestamp is bus time, SimSync number × period + the frame's order in the
// tick on its channel (1 µs per frame), counted from the first planning (hold) tick; the
// simulated time t of the run is that minus release_offset_s. Real time: wall-clock time,
// as candump -l. The file also gives the wall-clock span of the run.
#pragma once

#include <cstdint>
#include <string>

namespace gw::sim::trace {

struct TraceClockInfo {
  bool simulated = true;          // lockstep bus time; false = wall clock
  double period_s = 0.01;
  long hold_ticks = 0;            // planning ticks before release
  std::uint64_t wall_start_us = 0, wall_end_us = 0;  // Unix epoch
};

// Returns false (and leaves no half file) when the file cannot be written.
bool write_trace_clock(const std::string& dir, const TraceClockInfo& info);

}  // namespace gw::sim::trace

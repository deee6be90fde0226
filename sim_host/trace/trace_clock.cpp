#include "sim_host/trace/trace_clock.hpp"

#include <cstdio>

namespace gw::sim::trace {

bool write_trace_clock(const std::string& dir, const TraceClockInfo& c) {
  const std::string path = dir + "/clock.json", tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f,
               "{\n  \"timestamps\": \"%s\",\n  \"period_s\": %.9g,\n  \"in_tick_step_us\": %d,\n"
               "  \"hold_ticks\": %ld,\n  \"release_offset_s\": %.6f,\n"
               "  \"wall_start_unix_us\": %llu,\n  \"wall_end_unix_us\": %llu\n}\n",
               c.simulated ? "simulated" : "wall", c.period_s, c.simulated ? 1 : 0, c.hold_ticks,
               c.simulated ? static_cast<double>(c.hold_ticks) * c.period_s : 0.0,
               static_cast<unsigned long long>(c.wall_start_us), static_cast<unsigned long long>(c.wall_end_us));
  const bool ok = std::fclose(f) == 0;
  return ok && std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace gw::sim::trace

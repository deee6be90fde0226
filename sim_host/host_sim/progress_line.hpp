// The live progress line of a long run: simulated time, real-time factor, vehicles past each
// light, redrawn in place (carriage return) at most 5 times a second — and nothing at all when
// the output is not a terminal.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include <fmt/format.h>

#include "sim_host/host_sim/host_config.hpp"

namespace gw::sim {

// The text of one progress line (no control characters), e.g.
// "t = 123.4 s  x 41.2 real time  light 1 @600 m: 20/20  light 2 @2000 m: 7/20".
// format_progress_to appends it to `out` (no allocation once `out` has room: the run phase's
// redraws reuse one buffer); format_progress returns it as a string.
void format_progress_to(fmt::memory_buffer& out, const Progress& p, const std::vector<double>& light_positions_m);
std::string format_progress(const Progress& p, const std::vector<double>& light_positions_m);

class ProgressLine {
 public:
  static constexpr std::uint64_t kMinRedrawNs = 200'000'000;  // ≤ 5 redraws per second

  // enabled = false: update() and finish() print nothing (use isatty(fileno(out))).
  ProgressLine(std::FILE* out, bool enabled, std::vector<double> light_positions_m);
  void update(const Progress& p);
  // Clears the line so the next output starts on a clean line.
  void finish();
  long redraws() const { return redraws_; }

 private:
  std::FILE* out_;
  bool enabled_;
  std::vector<double> lights_;
  fmt::memory_buffer line_;  // the line being drawn, reused by every redraw
  std::uint64_t last_ns_ = 0;
  std::size_t last_len_ = 0;
  long redraws_ = 0;
};

}  // namespace gw::sim

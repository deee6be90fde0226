// The live progress line of a long run: simulated time, real-time factor, vehicles past each
// light, redrawn in place (carriage return) at most 5 times a second — and nothing at all when
// the output is not a terminal.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "sim_host/host_sim/host_config.hpp"

namespace gw::sim {

// The text of one progress line (no control characters), e.g.
// "t = 123.4 s  x 41.2 real time  light 1 @600 m: 20/20  light 2 @2000 m: 7/20".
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
  std::uint64_t last_ns_ = 0;
  std::size_t last_len_ = 0;
  long redraws_ = 0;
};

}  // namespace gw::sim

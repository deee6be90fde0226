#include "sim_host/host_sim/progress_line.hpp"

#include <time.h>

#include <fmt/format.h>

namespace gw::sim {

std::string format_progress(const Progress& p, const std::vector<double>& light_positions_m) {
  if (p.planning) return fmt::format("planning: {} hold ticks, {:.1f} s wall", p.hold_ticks, p.wall_s);
  const double rtf = p.wall_s > 0.0 ? p.sim_s / p.wall_s : 0.0;
  std::string s = fmt::format("t = {:.1f} s  x{:.1f} real time", p.sim_s, rtf);
  for (std::size_t i = 0; i < p.past_light.size(); ++i)
    s += fmt::format("  light {} @{:.0f} m: {}/{}", i + 1, i < light_positions_m.size() ? light_positions_m[i] : 0.0,
                     p.past_light[i], p.vehicles);
  return s;
}

ProgressLine::ProgressLine(std::FILE* out, bool enabled, std::vector<double> light_positions_m)
    : out_(out), enabled_(enabled), lights_(std::move(light_positions_m)) {}

void ProgressLine::update(const Progress& p) {
  if (!enabled_) return;
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  const std::uint64_t now = static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
  if (redraws_ > 0 && now - last_ns_ < kMinRedrawNs) return;
  last_ns_ = now;
  const std::string line = format_progress(p, lights_);
  // Pad with spaces to erase the rest of a longer previous line.
  const std::size_t pad = last_len_ > line.size() ? last_len_ - line.size() : 0;
  fmt::print(out_, "\r{}{}", line, std::string(pad, ' '));
  std::fflush(out_);
  last_len_ = line.size();
  ++redraws_;
}

void ProgressLine::finish() {
  if (!enabled_ || redraws_ == 0) return;
  fmt::print(out_, "\r{}\r", std::string(last_len_, ' '));
  std::fflush(out_);
}

}  // namespace gw::sim

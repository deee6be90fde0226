#include "sim_host/host_sim/progress_line.hpp"

#include <time.h>

#include <iterator>

#include <fmt/format.h>

namespace gw::sim {

void format_progress_to(fmt::memory_buffer& out, const Progress& p, const std::vector<double>& light_positions_m) {
  auto it = std::back_inserter(out);
  if (p.planning) {
    fmt::format_to(it, "planning: {} hold ticks, {:.1f} s wall", p.hold_ticks, p.wall_s);
    return;
  }
  const double rtf = p.wall_s > 0.0 ? p.sim_s / p.wall_s : 0.0;
  fmt::format_to(it, "t = {:.1f} s  x{:.1f} real time", p.sim_s, rtf);
  for (std::size_t i = 0; i < p.past_light.size(); ++i)
    fmt::format_to(it, "  light {} @{:.0f} m: {}/{}", i + 1,
                   i < light_positions_m.size() ? light_positions_m[i] : 0.0, p.past_light[i], p.vehicles);
}

std::string format_progress(const Progress& p, const std::vector<double>& light_positions_m) {
  fmt::memory_buffer b;
  format_progress_to(b, p, light_positions_m);
  return fmt::to_string(b);
}

// Room for the longest line of the route's lights (each "  light N @X m: a/b" is < 48
// characters), so that no redraw grows the buffer.
ProgressLine::ProgressLine(std::FILE* out, bool enabled, std::vector<double> light_positions_m)
    : out_(out), enabled_(enabled), lights_(std::move(light_positions_m)) {
  line_.reserve(128 + 48 * lights_.size());
}

void ProgressLine::update(const Progress& p) {
  if (!enabled_) return;
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  const std::uint64_t now = static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
  if (redraws_ > 0 && now - last_ns_ < kMinRedrawNs) return;
  last_ns_ = now;
  line_.clear();
  line_.push_back('\r');
  format_progress_to(line_, p, lights_);
  const std::size_t len = line_.size() - 1;
  // Pad with spaces to erase the rest of a longer previous line.
  for (std::size_t i = len; i < last_len_; ++i) line_.push_back(' ');
  (void)std::fwrite(line_.data(), 1, line_.size(), out_);
  std::fflush(out_);
  last_len_ = len;
  ++redraws_;
}

void ProgressLine::finish() {
  if (!enabled_ || redraws_ == 0) return;
  fmt::print(out_, "\r{}\r", std::string(last_len_, ' '));
  std::fflush(out_);
}

}  // namespace gw::sim

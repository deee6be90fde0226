#include "sim_host/host_sim/release_pacer.hpp"

#include <algorithm>

namespace gw::sim {

ReleasePacer::ReleasePacer(hal::Clock& clock, double period_s)
    : clock_(clock), period_ns_(static_cast<std::uint64_t>(period_s * 1e9)) {}

void ReleasePacer::wait(long release) {
  const std::uint64_t deadline = epoch_ns_ + static_cast<std::uint64_t>(release) * period_ns_;
  if (clock_.now_ns() > deadline) ++stats_.overruns;
  (void)clock_.sleep_until_ns(deadline);
  const double late_us = static_cast<double>(clock_.now_ns() - deadline) / 1000.0;
  ++stats_.ticks;
  late_sum_us_ += late_us;
  stats_.max_late_us = std::max(stats_.max_late_us, late_us);
  stats_.mean_late_us = late_sum_us_ / static_cast<double>(stats_.ticks);
  if (late_us > kLateReleaseUs) ++stats_.late_over_1ms;
}

}  // namespace gw::sim

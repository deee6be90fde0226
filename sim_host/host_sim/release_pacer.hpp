// The host's real-time pacing: its tick n is released at the absolute time epoch + n·T on the
// given clock (hal::PosixClock in a run: CLOCK_MONOTONIC, clock_nanosleep TIMER_ABSTIME, so
// the releases do not drift), and each wake-up is measured against its deadline: release
// jitter and overruns (ReleaseStats). A release whose deadline has already passed is not
// skipped: the host runs it at once, late, and counts the overrun.
#pragma once

#include <cstdint>

#include "hal/clock.hpp"
#include "sim_host/host_sim/host_config.hpp"

namespace gw::sim {

// Lateness above which a release counts in ReleaseStats::late_over_1ms [µs].
inline constexpr double kLateReleaseUs = 1000.0;

class ReleasePacer {
 public:
  // clock must outlive the pacer; period_s: the host tick T.
  ReleasePacer(hal::Clock& clock, double period_s);

  // Release 0 is at epoch_ns (the clock's time base).
  void start(std::uint64_t epoch_ns) { epoch_ns_ = epoch_ns; }
  // Sleeps to release number `release` and records how late it woke.
  void wait(long release);

  // sched_policy is the caller's to fill in (rt_priority.hpp).
  ReleaseStats& stats() { return stats_; }
  const ReleaseStats& stats() const { return stats_; }

 private:
  hal::Clock& clock_;
  std::uint64_t period_ns_;
  std::uint64_t epoch_ns_ = 0;
  double late_sum_us_ = 0.0;
  ReleaseStats stats_;
};

}  // namespace gw::sim

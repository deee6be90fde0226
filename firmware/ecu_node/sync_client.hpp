// The ECU's side of the host's SimSync (docs/bus_protocol.md "SimSync"): the last SimSync
// accepted (Hold / Run / Stop, its Tick and Period), and at each release whether it is a Run
// release, on which tick, and whether the host's tick is late.
//
// Tick gaps: a Run SimSync whose Tick is not the previous one + 1. Late host ticks: on a
// free-running clock the ECU releases itself and the host's tick must keep up; a Run release
// without a new tick runs the control task on the previous tick's inputs, and
// kLateSyncReleases of them in a row (the host is late by more than a period) is one late
// host tick, counted once per episode (the node also counts it as a control deadline miss).
// On the lockstep clock every release is a new SimSync, so that never counts there.
#pragma once

#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/scheduler/task_table.hpp"

namespace gw::fw {

// Real time: this many Run releases in a row without a new SimSync tick = the host's tick is
// overdue by more than one period (one stale release is ordinary host/ECU phase jitter).
inline constexpr std::uint32_t kLateSyncReleases = 2;

struct SyncCounters {
  std::uint32_t tick_gaps = 0;  // Run SimSync whose Tick is not the previous + 1
  std::uint32_t sync_late = 0;  // late host ticks (episodes of kLateSyncReleases stale Run releases)
};

class SyncClient {
 public:
  struct ReleaseTick {
    bool run = false;         // the last SimSync says Run
    std::uint32_t tick = 0;   // its Tick
    bool host_late = false;   // this release completes a late-host-tick episode
  };

  // An accepted SimSync frame.
  void on_sync(const dbc::SimSync& m) {
    sync_ = m;
    seen_ = true;
    period_ms_ = m.period_ms;
  }
  // At each release, once: what the release runs, and the gap and lateness bookkeeping.
  ReleaseTick on_release() {
    ReleaseTick r;
    r.run = run();
    r.tick = sync_.tick;
    if (r.run) {
      const bool fresh = !run_seen_ || r.tick != last_tick_;
      if (run_seen_ && fresh && r.tick != last_tick_ + 1U) sat_inc(counters_.tick_gaps);
      run_seen_ = true;
      stale_run_releases_ = fresh ? 0U : stale_run_releases_ + 1U;
      if (stale_run_releases_ == kLateSyncReleases) {
        sat_inc(counters_.sync_late);
        r.host_late = true;
      }
    }
    last_tick_ = r.tick;
    return r;
  }

  bool seen() const { return seen_; }
  bool run() const { return seen_ && sync_.command == dbc::SimSyncCommand::run; }
  bool stop() const { return seen_ && sync_.command == dbc::SimSyncCommand::stop; }
  std::uint32_t tick() const { return sync_.tick; }
  // Tick of the last release (0 before the first).
  std::uint32_t last_tick() const { return last_tick_; }
  // A Run release has been served (the node is past its planning phase).
  bool run_seen() const { return run_seen_; }
  // The host's base period [ms], from the SimSync (the task table's until one came).
  std::uint8_t period_ms() const { return period_ms_; }
  double period_s() const { return period_ms_ / 1000.0; }
  const SyncCounters& counters() const { return counters_; }

 private:
  static void sat_inc(std::uint32_t& c) {
    if (c < UINT32_MAX) ++c;
  }

  dbc::SimSync sync_{};
  bool seen_ = false;
  std::uint8_t period_ms_ = static_cast<std::uint8_t>(kBasePeriodUs / 1000U);
  std::uint32_t last_tick_ = 0;
  bool run_seen_ = false;
  std::uint32_t stale_run_releases_ = 0;  // Run releases in a row without a new tick
  SyncCounters counters_{};
};

}  // namespace gw::fw

// The run's bus time as an attacker node overhears it on one channel: the SimSync frames of a
// greenwave run (docs/bus_protocol.md), Hold ticks of the planning phase, then Run ticks 0, 1, …
// from the release on. greenwave-attack paces its attacks by it — every N Run ticks — so that
// an attack has the same density per simulated second whatever the wall speed of a lockstep
// run, and it tells whether it was on the channel at the release (it heard Hold ticks and
// then Run tick 0), i.e. whether the attack covers the whole run phase.
#pragma once

#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"

namespace gw::sim {

class RunClock {
 public:
  // every_ticks: the pace of take_due() in Run ticks (>= 1).
  explicit RunClock(std::uint32_t every_ticks) : every_(every_ticks < 1U ? 1U : every_ticks) {}

  void on_sync(const dbc::SimSync& s) {
    if (s.command == dbc::SimSyncCommand::hold) {
      if (!running_) ++hold_syncs_;
      return;
    }
    if (s.command != dbc::SimSyncCommand::run) return;
    period_ms_ = s.period_ms;
    if (!running_) {
      running_ = true;
      first_run_tick_ = s.tick;
      next_due_ = s.tick;
    }
    tick_ = s.tick;
  }

  bool running() const { return running_; }
  // On the channel before the release: Hold ticks heard, and Run tick 0 was the first Run tick.
  bool heard_release() const { return running_ && hold_syncs_ > 0 && first_run_tick_ == 0U; }
  std::uint64_t hold_syncs() const { return hold_syncs_; }
  std::uint32_t first_run_tick() const { return first_run_tick_; }
  std::uint32_t tick() const { return tick_; }
  // Simulated length of a Run tick (SimSync PeriodMs), 0 before the release.
  double period_s() const { return static_cast<double>(period_ms_) / 1000.0; }

  // True once per every_ticks Run ticks, from the first Run tick heard on. Ticks that went by
  // while the attacker was not reading (several SimSyncs in one read) are due once, not each.
  bool take_due() {
    if (!running_ || tick_ < next_due_) return false;
    next_due_ = std::uint64_t{tick_} + every_;
    return true;
  }

 private:
  std::uint32_t every_;
  bool running_ = false;
  std::uint64_t hold_syncs_ = 0;
  std::uint32_t first_run_tick_ = 0;
  std::uint32_t tick_ = 0;
  std::uint8_t period_ms_ = 0;
  std::uint64_t next_due_ = 0;
};

}  // namespace gw::sim

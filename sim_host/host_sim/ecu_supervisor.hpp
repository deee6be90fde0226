// The host's watch over the ECU processes of a bus run: the faults that act on a process
// (FrameFaults::restart_due: a power cycle; stall_due: SIGSTOP, and SIGCONT once the stall's
// real time has passed), each ECU's heartbeat (its last EcuTickDone, real time: silent after
// HostConfig::heartbeat_timeout_s), nodes whose process has gone (HostHooks::check_nodes), and
// what the host saw of each restart and stall afterwards (RestartRecord, StallRecord).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "can_dbc/greenwave_dbc.hpp"
#include "hal/clock.hpp"
#include "sim_host/host_sim/host_config.hpp"

namespace gw::sim {

// Real time: how long a restarted ECU process may take to start and send its first
// EcuTickDone before the heartbeat check calls it silent (ASan start-up included).
inline constexpr double kRestartGraceS = 5.0;

class EcuSupervisor {
 public:
  // vehicles ECUs, nodes 1..vehicles; faults null = no restarts or stalls; clock (the host's
  // CLOCK_MONOTONIC) and hooks must outlive the supervisor. heartbeat_timeout_s applies in
  // real time only (realtime true).
  EcuSupervisor(std::size_t vehicles, bool realtime, double heartbeat_timeout_s, FrameFaults* faults,
                const HostHooks& hooks, const hal::Clock& clock);

  // The run starts now: every heartbeat window opens.
  void start();

  // Between two run ticks, at simulated time t_s: the restart and the stall the fault seam
  // asks for, and the end of a stall in progress. reports: the ECUs' as the host knows them
  // (the mode before a restart).
  void between_ticks(double t_s, const std::vector<EcuReport>& reports);
  // The run is over: a stalled process is continued (so it reads its Stop SimSync).
  void finish();

  // ECU k (0-based) sent its EcuTickDone for the current tick at simulated time t_s; period_s
  // is the tick (the missed ticks of a stall it ends).
  void on_tick_done(std::size_t k, double t_s, double period_s);
  // ECU k's EcuStatus after the release, at simulated time t_s: what a restart of it led to.
  void on_status(std::size_t k, dbc::Mode mode, double t_s);

  // Real time: the ECUs without an EcuTickDone for heartbeat_timeout_s (a stalled one and one
  // within its restart grace excepted), each with the reason.
  std::vector<NodeFailure> silent() const;
  // Nodes whose process has gone (HostHooks::check_nodes; empty without the hook).
  std::vector<NodeFailure> dead() const;

  std::vector<RestartRecord>& restarts() { return restarts_; }
  std::vector<StallRecord>& stalls() { return stalls_; }

 private:
  void restart_if_due(double t_s, const std::vector<EcuReport>& reports);
  void stall_if_due(double t_s);

  std::size_t n_;
  bool realtime_;
  double heartbeat_timeout_s_;
  FrameFaults* faults_;
  const HostHooks& hooks_;
  const hal::Clock& clock_;
  std::vector<std::uint64_t> last_seen_ns_;     // each ECU's last EcuTickDone
  std::vector<std::uint64_t> exempt_until_ns_;  // restarted: not silent before its first EcuTickDone or this
  int stalled_node_ = 0;                        // stall in progress (1-based), 0 = none
  std::uint64_t stall_start_ns_ = 0, stall_end_ns_ = 0;
  std::vector<RestartRecord> restarts_;
  std::vector<StallRecord> stalls_;
};

}  // namespace gw::sim

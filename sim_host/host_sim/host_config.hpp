// Configuration and outcome of one HostSimulator run, whatever the transport.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "firmware/scheduler/exec_histogram.hpp"
#include "sim_host/clock_mode/clock_mode.hpp"
#include "sim_host/host_sim/frame_faults.hpp"
#include "sim_host/world/light_change.hpp"
#include "sim_host/host_sim/v2v_relay.hpp"
#include "sim_host/results/run_result.hpp"
#include "sim_host/world/plant.hpp"

namespace gw::sim {

struct HostConfig {
  ClockMode clock = ClockMode::lockstep;
  V2vLinkConfig v2v{};
  // Lockstep: how long the host waits for every ECU's EcuTickDone before naming the late ones.
  double tick_timeout_s = 10.0;
  // Real time: an ECU without EcuTickDone for this long is reported silent.
  double heartbeat_timeout_s = 1.0;
  // Planning phase bound (Hold ticks) before the run fails for want of a profile.
  long max_hold_ticks = 500000;
  // candump logs <trace_dir>/<prefix>NN.log, one per channel ("" = none).
  std::string trace_dir;
  std::string channel_prefix = "gw";
  // Fault injection: before run tick `delay_sync_tick` the host sleeps `delay_sync_s`.
  long delay_sync_tick = -1;
  double delay_sync_s = 0.0;
  // Every other fault (frames, radio, radar, SPaT, ECU restarts) enters through this seam;
  // null = none (sim_host/faults builds one from --faults).
  std::shared_ptr<FrameFaults> faults;
  // A change of the lights' programs mid-run (--faults spat.change_*): the World's lights and
  // so the SPaT frames change at light_change.t_s; inactive = none.
  LightChange light_change{};
  // Real time: SCHED_FIFO priority of the host during the run, best effort (rt_priority.hpp;
  // 0 = stay SCHED_OTHER). Above the ECUs' (kEcuRtPriority).
  int rt_priority = 20;
  // The World's plant (sim_host/world/plant.hpp); null = greenwave's built-in plant.
  std::function<std::unique_ptr<Plant>()> plant;
  // Set (e.g. by a SIGINT handler) to end the run cleanly with what is recorded.
  const std::atomic<bool>* stop_flag = nullptr;
};

// A node the host gave up on, with the reason in words.
struct NodeFailure {
  int node = 0;  // 1-based vehicle / channel index
  std::string why;
};

inline constexpr std::size_t kModeLogCapacity = 1024;

struct ModeChange {
  double t_s = 0.0;
  int mode = 0;  // EcuStatus.Mode raw value (dbc::Mode)
};

// What the host learnt about one ECU from its EcuStatus / EcuTickDone frames.
struct EcuReport {
  int node = 0;
  bool ready = false;           // left Standby during the planning phase
  bool leader = false;          // Mode = DpTracking when it became ready
  bool condition1 = false, condition2 = false;
  int mode = 0;                 // last EcuStatus.Mode
  std::uint32_t deadline_misses = 0;
  std::uint32_t e2e_errors = 0;
  std::uint32_t rx_drops = 0;
  double task_load_pct = 0.0;
  std::uint32_t overruns = 0;        // EcuTickDone with Overrun set
  std::uint32_t max_exec_us = 0;     // max EcuTickDone.ControlExecTime
  // The changes of EcuStatus.Mode after release, the first kModeLogCapacity of them (a
  // follower whose beacons come and go changes mode thousands of times in a faulted run);
  // modes_not_logged counts the rest.
  std::vector<ModeChange> modes;
  std::uint32_t modes_not_logged = 0;
  // Room for the whole log, before the run: logging then never allocates.
  void reserve_mode_log() { modes.reserve(kModeLogCapacity); }
  void log_mode(double t_s, int m) {
    if (modes.size() < kModeLogCapacity) {
      modes.push_back({t_s, m});
    } else if (modes_not_logged < UINT32_MAX) {
      ++modes_not_logged;
    }
  }
  // Driveline command supervision (command_watchdog.hpp): run ticks this vehicle spent on the
  // fallback deceleration because no SpeedCommand had arrived for kCommandTimeoutS.
  long command_lost_ticks = 0;
};

struct Progress {
  bool planning = false;
  long hold_ticks = 0;
  double sim_s = 0.0;
  double wall_s = 0.0;
  std::vector<int> past_light;  // vehicles whose front is past each light
  int vehicles = 0;
};

struct HostHooks {
  // Called after each tick's frames are on every channel (the in-process transport services
  // its ECU nodes here).
  std::function<void()> after_send;
  // Polled while waiting: nodes whose process has gone (empty when all are alive).
  std::function<std::vector<NodeFailure>()> check_nodes;
  std::function<void(const Progress&)> progress;
  // Power-cycles ECU `node` (1-based) now, between two ticks (FrameFaults::restart_due);
  // unset = the transport cannot.
  std::function<void(int node)> restart_node;
  // Stops (true: SIGSTOP) or continues (false: SIGCONT) the process of ECU `node`
  // (FrameFaults::stall_due); unset = the transport has no ECU processes.
  std::function<void(int node, bool stop)> pause_node;
  // Called with true at the release (before the first run tick) and with false after the
  // last one, before the Stop SimSync — or as soon as a stop request is seen (it may then be
  // called with false twice): the run phase, which the caller may measure.
  std::function<void(bool running)> run_phase;
};

// One ECU power cycle during the run and what the host saw of it afterwards (EcuStatus).
struct RestartRecord {
  int node = 0;
  double t_s = 0.0;
  int mode_before = 0;             // EcuStatus.Mode before the restart
  double first_status_t_s = -1.0;  // first EcuStatus after it (-1: none)
  double controlled_t_s = -1.0;    // first Mode Acc, Cacc or DpTracking after it (-1: never)
  double plan_t_s = -1.0;          // first Mode DpTracking after it: a plan again (-1: never)
};

// One ECU stall (SIGSTOP ... SIGCONT) during a real-time run and what the host saw of it.
struct StallRecord {
  int node = 0;
  double t_s = 0.0;           // simulated time of the SIGSTOP
  double ms = 0.0;            // requested stall [ms of real time]
  double stopped_ms = -1.0;   // measured SIGSTOP → SIGCONT [ms] (-1: never continued)
  double resumed_t_s = -1.0;  // simulated time of the SIGCONT
  double back_t_s = -1.0;     // first EcuTickDone after it (-1: none)
  long missed_ticks = 0;      // ticks without the node's EcuTickDone from the SIGSTOP to back_t_s
};

struct ReleaseStats {
  long ticks = 0;
  double max_late_us = 0.0;   // release jitter: actual wake-up minus absolute deadline
  double mean_late_us = 0.0;
  long late_over_1ms = 0;
  long overruns = 0;          // host tick work longer than the period
  std::string sched_policy;   // "SCHED_FIFO 20" or why not (rt_priority.hpp)
};

struct HostOutcome {
  RunResult result;
  bool ok = false;
  std::string error;                  // first line of the failure, "" when ok
  std::vector<NodeFailure> failures;  // the nodes named in `error`
  long hold_ticks = 0;
  long run_ticks = 0;
  double wall_s = 0.0;
  double planning_wall_s = 0.0;
  std::vector<EcuReport> ecus;
  ReleaseStats release{};  // real-time mode only
  std::uint64_t v2v_sent = 0, v2v_lost = 0, v2v_delivered = 0;
  std::uint64_t isotp_relayed = 0;
  std::uint64_t host_rx_drops = 0;  // ECU frames the host's decoders rejected
  // Of those, the E2E rejections: WRONGCRC, and REPEATED / WRONGSEQUENCE.
  std::uint64_t host_e2e_bad_crc = 0, host_e2e_bad_sequence = 0;
  std::vector<RestartRecord> restarts;
  std::vector<StallRecord> stalls;
  // Run ticks: VehicleState sent → the ECU's next SpeedCommand received (command_latency.hpp).
  gw::fw::ExecHistogram command_latency;
  std::vector<gw::fw::ExecHistogram> command_latency_by_node;
};

}  // namespace gw::sim

// One vehicle's ECU on its CAN channel: EcuApp (strategy + control) wrapped by the task table,
// the frame codecs and the ISO-TP plan transfer (docs/bus_protocol.md is the contract).
//
// Per serviced SimSync (lockstep) or per 10 ms release (real time) the node
//   1. drains the port: every frame through FrameDecoder (E2E, DLC, range; bad frames counted
//      and dropped, never acted on); the latest VehicleState / Radar / V2vBeaconRx / SPaT are
//      latched (SPaT is only checked: the plan uses the calibrated signal plan); ISO-TP
//      frames are queued for step 4;
//   2. Run ticks: control task (ControlInputs → EcuApp::control_step → SpeedCommand TX, and
//      V2vBeaconTx every beacon_every_ticks); Hold ticks: SpeedCommand "Standby, hold"
//      without touching the controller state;
//   3. every 10th Run tick and every Hold tick: planning task (EcuStatus; every 100th Run tick
//      also EcuDiag, outside the task's measured time: it reads the stack marks); then the DP slices
//      of the task table (EcuApp::plan_step) while planning is not done;
//   4. ISO-TP: queued frames to the channels, the own plan started when ready, poll
//      (≤ kPlanCfPerTick consecutive frames per tick);
//   5. EcuTickDone (the Tick of the (latest) SimSync, in both modes).
// Firmware rules: no heap, no exceptions, no OS headers. The object is large (the DP
// workspace inside EcuApp): the ECU image has one static instance, tests allocate it once.
#pragma once

#include <cstddef>
#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/app/ecu_app.hpp"
#include "firmware/can_codec/frame_decoder.hpp"
#include "firmware/can_codec/frame_encoder.hpp"
#include "firmware/ecu_node/port_ref.hpp"
#include "firmware/ecu_node/spat_input.hpp"
#include "firmware/isotp/isotp_channel.hpp"
#include "firmware/scheduler/scheduler.hpp"
#include "firmware/strategy/motion_profile.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "hal/task_stacks.hpp"

namespace gw::fw {

struct EcuNodeOptions {
  ScheduleMode mode = ScheduleMode::lockstep;
  // Beacon age (docs/bus_protocol.md "V2V beacon age"): a beacon carries no timestamp; it is
  // taken as sampled one control period before the tick in which it first arrived (the
  // protocol's minimum latency) plus this configured nominal extra latency.
  double beacon_nominal_latency_s = 0.0;
  // V2vBeaconTx every this many control ticks (scenario rates.v2v_hz: 10 Hz → 10).
  int beacon_every_ticks = 10;
  // Host-clock measurements on the bus (EcuTickDone.ControlExecTime / Overrun, EcuStatus
  // TaskLoad / DeadlineMisses). They are the only payload bytes of a lockstep trace that
  // differ between two identical runs; false sends 0 there (the node's stats keep them) so
  // that traces compare byte for byte.
  bool measured_fields_on_bus = true;
  // Where the task bodies run: each on its own stack (the platform measures its depth), or,
  // when null, on the caller's. Must outlive the node.
  hal::TaskStacks* stacks = nullptr;
};

// Saturating diagnostic counters of the node (the E2E / decoder drops are in decoder()).
struct EcuNodeCounters {
  std::uint32_t ticks = 0;            // serviced ticks, Hold + Run
  std::uint32_t hold_ticks = 0;
  std::uint32_t run_ticks = 0;
  std::uint32_t tick_gaps = 0;        // Run SimSync whose Tick is not the previous + 1
  // Real time: the host's Run SimSync overdue by more than one period (kLateSyncReleases
  // Run releases in a row without a new tick); each is also a control deadline miss.
  std::uint32_t sync_late = 0;
  std::uint32_t dp_releases = 0;                // releases (ticks) that ran at least one DP slice
  std::uint32_t dp_slices_max_per_release = 0;  // most DP slices in one release
  std::uint32_t beacons_received = 0;
  std::uint32_t plan_rx_ok = 0;       // predecessor tables received, CRC-checked and handed over
  std::uint32_t plan_rx_bad = 0;      // received but failed deserialize (CRC, magic, length)
  std::uint32_t plan_rx_isotp_errors = 0;  // ISO-TP receptions aborted (N_Cr, wrong SN, ...)
  std::uint32_t plan_tx_started = 0;
  std::uint32_t plan_tx_ok = 0;
  std::uint32_t plan_tx_failed = 0;   // N_Bs timeout (nobody answered), N_As, overflow, ...
  std::uint32_t isotp_queue_overflows = 0;
  std::uint32_t tx_failures = 0;      // port refused a frame
  std::uint32_t spat_changes = 0;     // SPaT differed from the planned timing: EcuApp::update_spat
  // A Run tick came before any Hold tick: the node started (was restarted) mid-run without
  // its planning phase (EcuApp::resume_in_run).
  std::uint32_t restarts_without_plan = 0;
  std::uint32_t platoon_fwd_overflows = 0;  // PlatoonReport frames to pass on beyond the queue
  TableError last_table_error = TableError::kOk;
  isotp::Result last_plan_tx_result = isotp::Result::kOk;
};

// Lockstep plan-transfer pacing: our receiver announces BS = 0, STmin = 0 (no FC after the
// first), and the sender is polled once per tick with at most this many frames per poll, so a
// channel carries ≤ kPlanCfPerTick · 135 bit per 10 ms of ISO-TP (21.6 % of 500 kbit/s at 8).
inline constexpr std::uint16_t kPlanCfPerTick = 8;
// Real time: this many Run releases in a row without a new SimSync tick = the host's tick is
// overdue by more than one period (one stale release is ordinary host/ECU phase jitter).
inline constexpr std::uint32_t kLateSyncReleases = 2;
// Real time: STmin announced by our receiver (can_dbc/README.md: STmin ≥ 2 ms).
inline constexpr std::uint8_t kRealtimeStMinRaw = 2;  // ISO 15765-2 §9.6.5.4: 0x02 = 2 ms
inline constexpr std::size_t kIsoTpQueueCapacity = 32;
// PlatoonReport frames received in one tick and passed on in the next (one per light per
// follower behind: 32 followers × 8 lights would need more; a tick carries far fewer).
inline constexpr std::size_t kPlatoonFwdCapacity = 64;
// A light counts as changed (EcuApp::update_spat, a leader re-plans) only when this many
// SPaT samples in a row agree on the same new timing: one late or stale frame (a bus delay
// shifts its time-to-change) must not make every leader re-plan. Named default: 3 samples,
// 0.3 s at the 10 Hz SPaT rate.
inline constexpr std::uint8_t kSpatConfirmSamples = 3;
// EcuDiag every this many Run planning releases: 10 × 100 ms = the DBC's 1000 ms cycle.
inline constexpr std::uint32_t kDiagEveryPlanningReleases =
    dbc::EcuDiag::kCycleTimeMs * 1000U / task_spec(TaskId::planning).period_us;

class EcuNode {
 public:
  EcuNode();
  EcuNode(const EcuNode&) = delete;
  EcuNode& operator=(const EcuNode&) = delete;

  // cal: the ECU's calibration (firmware/app/ecu_calibration.hpp); port: its channel.
  // Port and clock must outlive the node. Lockstep, default options.
  void init(const EcuCalibration& cal, hal::CanPort& port, const hal::Clock& clock);
  void init(const EcuCalibration& cal, hal::CanPort& port, const hal::Clock& clock, const EcuNodeOptions& opt);

  // Lockstep: reads every frame waiting on the port (receive with timeout 0) and, on a
  // SimSync, runs that tick and answers. Returns the number of ticks completed (0 or 1
  // normally; frames after a SimSync in the same call belong to the next tick and wait).
  int service();
  // Real time: one release of the 10 ms base period, nominally at release_ns (clock time
  // base). Drains the port, runs the tick per the latest SimSync command (Hold / Run; no
  // SimSync yet counts as Hold) and answers. Returns 1.
  int service_release(std::uint64_t release_ns);
  // Real time, between releases: sends the plan-transfer consecutive frames that STmin now
  // allows (the 10 ms tick alone would pace a 15 kB table at one CF per tick).
  void poll_transport() { plan_tx_.sender().poll(local_time_us()); }
  bool transport_busy() const { return plan_tx_busy_; }

  // SimSync Command = Stop was received (the main loop exits).
  bool stop_requested() const { return stop_; }
  // Own profile ready (EcuStatus.Mode has left Standby).
  bool ready() const { return app_.plan_phase() == PlanPhase::ready; }
  std::uint32_t last_tick() const { return last_tick_; }
  std::uint32_t frames_received() const { return frames_received_; }

  // Diagnostics for the profiler and the tests.
  const EcuApp& app() const { return app_; }
  const TaskStats& task_stats(TaskId id) const { return sched_.stats(id); }
  const Scheduler& scheduler() const { return sched_; }
  const FrameDecoder& decoder() const { return decoder_; }
  const EcuNodeCounters& counters() const { return counters_; }
  const ControlOutputs& last_outputs() const { return last_out_; }
  const MotionProfile& predecessor_profile() const { return pred_profile_; }
  bool has_predecessor_profile() const { return have_pred_; }

 private:
  struct Latched {
    dbc::VehicleState vehicle{};
    dbc::Radar radar{};
    bool beacon_valid = false;
    bool beacon_fresh = false;  // arrived since the last tick: stamped with that tick's time
    double beacon_rx_s = 0.0;   // simulated time of the tick in which it arrived
    dbc::V2vBeaconRx beacon{};
    bool sync_seen = false;
    dbc::SimSync sync{};
    SpatSample spat[kMaxLights] = {};
    bool spat_fresh = false;
    bool spat_new[kMaxLights] = {};   // arrived since the last tick
    double spat_rx_s[kMaxLights] = {};  // simulated time of the tick in which it arrived
  };

  // Returns true when the frame was an accepted SimSync (the caller then runs the tick).
  bool handle_frame(const hal::CanFrame& f);
  void run_tick(bool run, std::uint32_t tick, std::uint64_t release_ns);
  // Runs f() as task `id`: on its own stack when opt_.stacks is set.
  template <class F>
  void run_task(TaskId id, F& f) {
    if (opt_.stacks == nullptr) {
      f();
      return;
    }
    opt_.stacks->run(static_cast<std::size_t>(id), [](void* p) { (*static_cast<F*>(p))(); }, &f);
  }
  void note_run_sync(std::uint32_t tick);
  // The task entry points are never inlined: each is one symbol, where an instruction
  // counter (tools/callgrind_tasks.py) or a debugger finds the task.
  [[gnu::noinline]] std::uint64_t control_task(double now_s, std::uint64_t release_index);
  void hold_command();
  [[gnu::noinline]] void planning_task(bool run, double now_s);
  void apply_spat(double now_s);
  [[gnu::noinline]] void dp_slices();
  void isotp_step();
  void on_plan_received();
  // Platoon-aware leader plan (ecu_node_platoon.cpp).
  void platoon_round_rx(const dbc::PlatoonRoundRx& m);
  void platoon_report_rx(const dbc::PlatoonReportRx& m);
  void platoon_tx();
  void send_platoon_report(const dbc::PlatoonReportRx& m);
  void send_platoon_round(const RoundHeader& h);
  void start_plan_tx();
  void send_speed_command();
  void send_beacon();
  void send_status();
  void send_diag();
  void send_tick_done(std::uint32_t tick, std::uint64_t control_exec_ns);
  template <class Msg>
  void send(const Msg& m);
  std::uint64_t local_time_us() const;
  std::uint32_t local_time_ms() const;
  static void sat_inc(std::uint32_t& c) {
    if (c < UINT32_MAX) ++c;
  }

  PortRef port_;
  std::uint32_t sent_at_tick_done_ = 0;  // port_.sent() after the last EcuTickDone
  isotp::Channel plan_rx_;
  isotp::Channel plan_tx_;
  EcuApp app_;
  FrameDecoder decoder_;
  FrameEncoder encoder_;
  Scheduler sched_;
  const hal::Clock* clock_ = nullptr;
  EcuNodeOptions opt_{};
  Latched in_{};
  ControlOutputs last_out_{};
  EcuNodeCounters counters_{};
  TrajectoryTable table_{};
  MotionProfile pred_profile_{};
  bool have_pred_ = false;
  bool plan_tx_started_ = false;
  bool plan_tx_busy_ = false;
  bool stop_ = false;
  std::uint8_t period_ms_ = 10;
  std::uint64_t node_ticks_ = 0;  // serviced ticks: the lockstep ISO-TP / E2E time base
  std::uint64_t hold_ticks_ = 0;
  std::uint32_t last_tick_ = 0;
  bool run_seen_ = false;
  std::uint32_t stale_run_releases_ = 0;  // real time: Run releases in a row without a new tick
  std::uint32_t frames_received_ = 0;
  gw::model::SignalTiming spat_candidate_[kMaxLights] = {};  // a change seen, not yet confirmed
  std::uint8_t spat_agree_[kMaxLights] = {};                 // samples in a row agreeing on it
  std::uint64_t last_control_exec_ns_ = 0;
  std::uint32_t rx_abort_total_ = 0;
  std::uint32_t diag_countdown_ = 0;  // Run planning releases since the last EcuDiag
  hal::CanFrame isotp_queue_[kIsoTpQueueCapacity] = {};
  std::size_t isotp_queued_ = 0;
  dbc::PlatoonReportRx platoon_fwd_[kPlatoonFwdCapacity] = {};
  std::size_t platoon_fwd_count_ = 0;
  std::uint32_t sent_table_seq_ = 0;
  std::uint8_t plan_rx_buf_[kMaxSerializedTableBytes] = {};
  std::uint8_t plan_tx_buf_[kMaxSerializedTableBytes] = {};
  std::uint8_t plan_tx_fc_buf_[8] = {};  // the TX channel's receiver never gets data (FC only)
};

// EcuApp (≈ 4.4 MB, DP workspace) + 2 × 16 kB plan buffers + tables and profiles.
inline constexpr std::size_t kEcuNodeRamBudget = std::size_t{1} * 1024U * 1024U;
static_assert(sizeof(EcuNode) <= kEcuNodeRamBudget, "EcuNode exceeds the ECU RAM budget");

}  // namespace gw::fw

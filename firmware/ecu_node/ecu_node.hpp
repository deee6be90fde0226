// One vehicle's ECU on its CAN channel: EcuApp (strategy + control) wrapped by the task table,
// the frame codecs and the ISO-TP plan transfer (docs/bus_protocol.md is the contract).
//
// The node runs the releases its clock hands out (hal::Clock::wait_release): a real-time
// clock releases every 10 ms, the lockstep clock on each SimSync (hal/lockstep); the node does
// not know which. Per release it
//   1. drains the port: every frame through FrameDecoder (E2E, DLC, range; bad frames counted
//      and dropped, never acted on); the latest VehicleState / Radar / V2vBeaconRx / SPaT /
//      SimSync are latched (SPaT is only checked: the plan uses the calibrated signal plan);
//      ISO-TP frames are queued for step 4;
//   2. Run releases (latest SimSync Command = Run): control task (ControlInputs →
//      EcuApp::control_step → SpeedCommand TX, and V2vBeaconTx every beacon_every_ticks);
//      Hold releases (no SimSync yet, or Hold): SpeedCommand "Standby, hold" without touching
//      the controller state;
//   3. every 10th Run release and every Hold release: planning task (EcuStatus; every 100th
//      Run release also EcuDiag, outside the task's measured time: it reads the stack marks);
//      then the DP slices of the task table (EcuApp::plan_step) while planning is not done;
//   4. ISO-TP: queued frames to the channels, the own plan started when ready, poll
//      (≤ kPlanCfPerTick consecutive frames per release);
//   5. EcuTickDone (the Tick of the latest SimSync).
// Firmware rules: no heap, no exceptions, no OS headers. The object is large (the DP
// workspace inside EcuApp): the ECU image has one static instance, tests allocate it once.
#pragma once

#include <cstddef>
#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/app/ecu_app.hpp"
#include "firmware/can_codec/frame_decoder.hpp"
#include "firmware/can_codec/frame_encoder.hpp"
#include "firmware/ecu_node/plan_transfer.hpp"
#include "firmware/ecu_node/port_ref.hpp"
#include "firmware/ecu_node/spat_input.hpp"
#include "firmware/ecu_node/sync_client.hpp"
#include "firmware/scheduler/scheduler.hpp"
#include "firmware/secoc/receiver.hpp"
#include "firmware/secoc/signer.hpp"
#include "firmware/strategy/motion_profile.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"
#include "firmware/util/fixed_vector.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "hal/task_stacks.hpp"

namespace gw::fw {

struct EcuNodeOptions {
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
  // SecOC keys of this ECU image (docs/secoc.md); disabled: SPaT and beacons unauthenticated.
  secoc::Provision secoc{};
  // The plan transfer over CAN FD (TX_DL 64, BRS; docs/canfd.md) instead of classic CAN.
  bool plan_fd = false;
};

// Saturating diagnostic counters of the node (the E2E / decoder drops are in decoder(); the
// plan transfer's and the SimSync client's own are copied in at each release).
struct EcuNodeCounters : PlanTransferCounters, SyncCounters {
  std::uint32_t ticks = 0;            // serviced ticks, Hold + Run
  std::uint32_t hold_ticks = 0;
  std::uint32_t run_ticks = 0;
  std::uint32_t dp_releases = 0;                // releases (ticks) that ran at least one DP slice
  std::uint32_t dp_slices_max_per_release = 0;  // most DP slices in one release
  std::uint32_t beacons_received = 0;
  std::uint32_t tx_failures = 0;      // port refused a frame
  std::uint32_t spat_changes = 0;     // SPaT differed from the planned timing: EcuApp::update_spat
  // A Run tick came before any Hold tick: the node started (was restarted) mid-run without
  // its planning phase (EcuApp::resume_in_run).
  std::uint32_t restarts_without_plan = 0;
  std::uint32_t platoon_fwd_overflows = 0;  // PlatoonReport frames to pass on beyond the queue
};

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

  // cal: the ECU's calibration (firmware/app/ecu_calibration.hpp); port: its channel (for
  // the lockstep clock, hal::LockstepClock::port()); clock: the releases and the time base.
  // Port and clock must outlive the node. Default options.
  void init(const EcuCalibration& cal, hal::CanPort& port, hal::Clock& clock);
  void init(const EcuCalibration& cal, hal::CanPort& port, hal::Clock& clock, const EcuNodeOptions& opt);

  // Waits up to timeout_us (0 = poll) for the clock's next release and runs it. Frames that
  // come before any release is due are drained (decoded and latched) without running a task.
  // Returns the number of releases run (0 or 1).
  int step(std::uint64_t timeout_us);
  int service() { return step(0); }
  // Runs release r now: drains the port, runs the tasks due per the latest SimSync command
  // (Hold / Run; no SimSync yet counts as Hold) and answers. Returns 1 (0 after a Stop).
  int service_release(const hal::Release& r);
  // Between releases (only a free-running clock has time there): sends the plan-transfer
  // consecutive frames that STmin now allows (the 10 ms release alone would pace a 15 kB
  // table at one CF per release).
  void poll_transport() { poll_plan_tx(); }
  bool transport_busy() const { return plan_.busy(); }

  // SimSync Command = Stop was received (the main loop exits).
  bool stop_requested() const { return state_.stop; }
  // Own profile ready (EcuStatus.Mode has left Standby).
  bool ready() const { return app_.plan_phase() == PlanPhase::ready; }
  std::uint32_t last_tick() const { return state_.sync.last_tick(); }
  std::uint32_t frames_received() const { return state_.frames_received; }

  // Diagnostics for the profiler and the tests.
  const EcuApp& app() const { return app_; }
  const TaskStats& task_stats(TaskId id) const { return sched_.stats(id); }
  const Scheduler& scheduler() const { return sched_; }
  // End-to-end latency of the control path on the host clock (monotonic_raw_ns): from the
  // node reading a VehicleState frame off its port to the end of the Run control release
  // that sent the SpeedCommand computed from it. When several arrive before one release,
  // the newest (the one the command used) is timed. Hold releases measure nothing.
  const ExecHistogram& input_to_command_latency() const { return input_latency_; }
  const FrameDecoder& decoder() const { return decoder_; }
  const EcuNodeCounters& counters() const { return state_.counters; }
  const ControlOutputs& last_outputs() const { return state_.last_out; }
  const MotionProfile& predecessor_profile() const {
    return plan_.predecessor() != nullptr ? *plan_.predecessor() : no_profile_;
  }
  bool has_predecessor_profile() const { return plan_.predecessor() != nullptr; }
  const secoc::Receiver& secoc() const { return secoc_rx_; }

 private:
  struct Latched {
    dbc::VehicleState vehicle{};
    bool vehicle_pending = false;       // read since the last control release
    std::uint64_t vehicle_rx_raw_ns = 0;  // when, on clock_->monotonic_raw_ns()
    dbc::Radar radar{};
    bool beacon_valid = false;
    bool beacon_fresh = false;  // arrived since the last tick: stamped with that tick's time
    double beacon_rx_s = 0.0;   // simulated time of the tick in which it arrived
    dbc::V2vBeaconRx beacon{};
    SpatSample spat[kMaxLights] = {};
    bool spat_fresh = false;
    bool spat_new[kMaxLights] = {};   // arrived since the last tick
    double spat_rx_s[kMaxLights] = {};  // simulated time of the tick in which it arrived
  };

  // Returns true when the frame was an accepted SimSync (the caller then runs the tick).
  // SecOC gate first (ecu_node_secoc.cpp), then decode_frame.
  bool handle_frame(const hal::CanFrame& f);
  void drain();
  void run_tick(bool run, std::uint32_t tick, const hal::Release& release);
  bool decode_frame(const hal::CanFrame& f);
  std::uint32_t secoc_anchor() const;
  void send_secured_beacon(const dbc::V2vBeaconTx& m);
  void send_secoc_diag(bool periodic_due);
  // The task entry points (the rows of kTaskTable name them; Scheduler::run_release calls
  // them) are never inlined: each is one symbol, where an instruction counter
  // (tools/callgrind_tasks.py) or a debugger finds the task.
  [[gnu::noinline]] void control_task(const TaskRelease& r);
  [[gnu::noinline]] void planning_task(const TaskRelease& r);
  [[gnu::noinline]] void dp_slices(const TaskRelease& r);
  // The rows' entry points (TaskBodies) on this node. Every virtual is inline (no key
  // function), so host code built with RTTI gets the type info this firmware library omits.
  class Tasks final : public TaskBodies {
   public:
    explicit Tasks(EcuNode& n) : node_(&n) {}
    void control_task(const TaskRelease& r) override { node_->control_task(r); }
    void planning_task(const TaskRelease& r) override { node_->planning_task(r); }
    void dp_slices(const TaskRelease& r) override { node_->dp_slices(r); }

   private:
    EcuNode* node_;
  };
  void hold_command();
  void apply_spat(double now_s);
  void isotp_step();
  void poll_plan_tx();
  // Platoon-aware leader plan (ecu_node_platoon.cpp).
  void platoon_round_rx(const dbc::PlatoonRoundRx& m);
  void platoon_report_rx(const dbc::PlatoonReportRx& m);
  void platoon_tx();
  void send_platoon_report(const dbc::PlatoonReportRx& m);
  void send_platoon_round(const RoundHeader& h);
  dbc::Mode current_mode() const;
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
  Tasks tasks_{*this};
  PlanTransfer plan_;
  EcuApp app_;
  FrameDecoder decoder_;
  FrameEncoder encoder_;
  Scheduler sched_;
  hal::Clock* clock_ = nullptr;
  EcuNodeOptions opt_{};
  MotionProfile no_profile_{};  // predecessor_profile() before one came
  // Power-on state: reset as one by init() (state_ = {}).
  struct State {
    std::uint32_t sent_at_tick_done = 0;  // port_.sent() after the last EcuTickDone
    Latched in{};
    ControlOutputs last_out{};
    EcuNodeCounters counters{};
    bool stop = false;
    SyncClient sync{};  // the host's SimSync: Hold / Run / Stop, tick, period, gaps, late ticks
    std::uint32_t frames_received = 0;
    gw::model::SignalTiming spat_candidate[kMaxLights] = {};  // a change seen, not yet confirmed
    std::uint8_t spat_agree[kMaxLights] = {};                 // samples in a row agreeing on it
    std::uint64_t last_control_exec_ns = 0;
    std::uint64_t release_start_us = 0;  // local time at the start of the current release
    std::uint32_t diag_countdown = 0;    // Run planning releases since the last EcuDiag
    std::uint32_t secoc_alarms_reported = 0;  // alarm rising edges already sent in SecOcDiag
    FixedVector<dbc::PlatoonReportRx, kPlatoonFwdCapacity> platoon_fwd{};  // reports to pass on next release
    std::uint32_t sent_table_seq = 0;  // the last EcuApp table sequence sent (platoon rounds)
  };
  State state_{};
  ExecHistogram input_latency_{};
  secoc::Receiver secoc_rx_;
  secoc::Signer beacon_signer_;
  secoc::FreshnessCounter beacon_fv_{};
};

// EcuApp (≈ 740 KB, of which the DP workspace is 522 KB) + 2 × 16 kB plan buffers + tables and
// profiles: ≈ 945 KB.
inline constexpr std::size_t kEcuNodeRamBudget = std::size_t{1} * 1024U * 1024U;
static_assert(sizeof(EcuNode) <= kEcuNodeRamBudget, "EcuNode exceeds the ECU RAM budget");

}  // namespace gw::fw

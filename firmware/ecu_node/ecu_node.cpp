// EcuNode: the tick — which tasks run, in which order, measured where (task_table.hpp).
// Frame handling, encoding and the ISO-TP plan transfer are in ecu_node_io.cpp.
#include "firmware/ecu_node/ecu_node.hpp"

#include <new>

namespace gw::fw {

namespace {

// The plan channels of docs/bus_protocol.md: we receive the predecessor's plan on 0x600 and
// flow-control it on 0x601; we send ours on 0x602 and get its flow control on 0x603.
isotp::Config plan_rx_config(ScheduleMode mode) {
  isotp::Config c;
  c.rx_id = dbc::IsoTpPlanRx::kId;
  c.tx_id = dbc::IsoTpPlanRxFc::kId;
  c.padding = true;  // the DBC declares 8-byte ISO-TP frames
  c.block_size = 0;  // one FC per transfer; pacing is by STmin / frames per tick
  c.st_min_raw = mode == ScheduleMode::realtime ? kRealtimeStMinRaw : 0;
  c.max_frames_per_poll = kPlanCfPerTick;
  return c;
}

isotp::Config plan_tx_config() {
  isotp::Config c;
  c.tx_id = dbc::IsoTpPlanTx::kId;
  c.rx_id = dbc::IsoTpPlanTxFc::kId;
  c.padding = true;
  c.max_frames_per_poll = kPlanCfPerTick;
  return c;
}

}  // namespace

EcuNode::EcuNode()
    : plan_rx_(plan_rx_config(ScheduleMode::lockstep), port_, plan_rx_buf_, sizeof(plan_rx_buf_)),
      plan_tx_(plan_tx_config(), port_, plan_tx_fc_buf_, sizeof(plan_tx_fc_buf_)),
      decoder_(dbc::Node::kEcu) {}

void EcuNode::init(const EcuCalibration& cal, hal::CanPort& port, const hal::Clock& clock) {
  init(cal, port, clock, EcuNodeOptions{});
}

void EcuNode::init(const EcuCalibration& cal, hal::CanPort& port, const hal::Clock& clock,
                   const EcuNodeOptions& opt) {
  port_.bind(&port);
  sent_at_tick_done_ = port_.sent();
  clock_ = &clock;
  opt_ = opt;
  if (opt_.beacon_every_ticks < 1) opt_.beacon_every_ticks = 1;
  // The channels fix their configuration at construction (isotp::Channel is not assignable);
  // the STmin our receiver announces depends on the clock mode, so they are rebuilt in place.
  // Placement new: no heap, the storage is the member itself; the destructor is trivial.
  plan_rx_.~Channel();
  new (&plan_rx_) isotp::Channel(plan_rx_config(opt_.mode), port_, plan_rx_buf_, sizeof(plan_rx_buf_));  // init-only placement, no heap
  plan_tx_.~Channel();
  new (&plan_tx_) isotp::Channel(plan_tx_config(), port_, plan_tx_fc_buf_, sizeof(plan_tx_fc_buf_));  // init-only placement, no heap
  app_.init(cal);
  decoder_ = FrameDecoder(dbc::Node::kEcu);
  encoder_ = FrameEncoder();
  sched_.init(clock, opt_.mode);
  in_ = Latched{};
  last_out_ = ControlOutputs{};
  counters_ = EcuNodeCounters{};
  table_.clear();
  pred_profile_ = MotionProfile{};
  have_pred_ = false;
  plan_tx_started_ = false;
  plan_tx_busy_ = false;
  stop_ = false;
  period_ms_ = static_cast<std::uint8_t>(kBasePeriodUs / 1000U);
  node_ticks_ = 0;
  hold_ticks_ = 0;
  last_tick_ = 0;
  run_seen_ = false;
  stale_run_releases_ = 0;
  frames_received_ = 0;
  for (int i = 0; i < kMaxLights; ++i) {
    spat_candidate_[i] = gw::model::SignalTiming{};
    spat_agree_[i] = 0;
  }
  isotp_queued_ = 0;
  platoon_fwd_count_ = 0;
  sent_table_seq_ = 0;
  rx_abort_total_ = 0;
  diag_countdown_ = 0;
}

int EcuNode::service() {
  hal::CanFrame f;
  while (!stop_ && port_.receive(f, 0) == hal::Status::kOk) {
    if (!handle_frame(f)) continue;
    // Everything the host sent before this SimSync has arrived (order per sender).
    const dbc::SimSync& s = in_.sync;
    if (s.command == dbc::SimSyncCommand::kStop) {
      stop_ = true;
      return 0;
    }
    const bool run = s.command == dbc::SimSyncCommand::kRun;
    if (run) {
      if (run_seen_ && s.tick != last_tick_ + 1U) sat_inc(counters_.tick_gaps);
      run_seen_ = true;
    }
    last_tick_ = s.tick;
    run_tick(run, s.tick, clock_->now_ns());
    return 1;
  }
  return 0;
}

int EcuNode::service_release(std::uint64_t release_ns) {
  hal::CanFrame f;
  while (!stop_ && port_.receive(f, 0) == hal::Status::kOk) {
    if (handle_frame(f) && in_.sync.command == dbc::SimSyncCommand::kStop) stop_ = true;
  }
  if (stop_) return 0;
  const bool run = in_.sync_seen && in_.sync.command == dbc::SimSyncCommand::kRun;
  if (run) note_run_sync(in_.sync.tick);
  last_tick_ = in_.sync.tick;
  run_tick(run, in_.sync.tick, release_ns);
  return 1;
}

// Real time: the ECU releases itself; the host's tick must keep up. A Run release without a
// new tick means the control task runs on the previous tick's inputs; kLateSyncReleases of
// them in a row (the host is late by more than a period) is the host sync overrun the ECU
// reports: counted once per episode in sync_late and as a control deadline miss.
void EcuNode::note_run_sync(std::uint32_t tick) {
  const bool fresh = !run_seen_ || tick != last_tick_;
  if (run_seen_ && fresh && tick != last_tick_ + 1U) sat_inc(counters_.tick_gaps);
  run_seen_ = true;
  stale_run_releases_ = fresh ? 0U : stale_run_releases_ + 1U;
  if (stale_run_releases_ == kLateSyncReleases) {
    sat_inc(counters_.sync_late);
    sched_.input_deadline_miss(TaskId::control);
  }
}

void EcuNode::run_tick(bool run, std::uint32_t tick, std::uint64_t release_ns) {
  ++node_ticks_;
  sat_inc(counters_.ticks);
  sat_inc(run ? counters_.run_ticks : counters_.hold_ticks);
  // Release index of the task table: the host's tick in lockstep Run (so the 100 ms tasks fall
  // on the ticks the in-process run uses), the Hold count before release, the own release
  // count in real time.
  std::uint64_t release_index = node_ticks_ - 1;
  if (opt_.mode == ScheduleMode::lockstep) release_index = run ? tick : hold_ticks_++;
  sched_.on_release(release_index, release_ns, run);
  const double now_s = static_cast<double>(tick) * (period_ms_ / 1000.0);
  if (in_.beacon_fresh) {
    in_.beacon_rx_s = now_s;
    in_.beacon_fresh = false;
  }
  for (int i = 0; i < kMaxLights; ++i) {
    if (!in_.spat_new[i]) continue;
    in_.spat_rx_s[i] = now_s;
    in_.spat_new[i] = false;
  }
  std::uint64_t control_ns = 0;
  if (run && counters_.hold_ticks == 0 && counters_.restarts_without_plan == 0 && !ready()) {
    sat_inc(counters_.restarts_without_plan);
    app_.resume_in_run(now_s, in_.vehicle.position, in_.vehicle.speed, in_.vehicle.accel);
    plan_tx_started_ = true;  // the successor planned long ago: no table to send mid-run
  }
  if (run) {
    auto control = [&] { control_ns = control_task(now_s, release_index); };
    run_task(TaskId::control, control);
  } else {
    hold_command();
  }
  if (!run || released_at(task_spec(TaskId::planning), release_index)) {
    auto planning = [&] { planning_task(run, now_s); };
    run_task(TaskId::planning, planning);
  }
  auto dp = [&] { dp_slices(); };
  run_task(TaskId::dp_slice, dp);
  isotp_step();
  send_tick_done(tick, control_ns);
}

std::uint64_t EcuNode::control_task(double now_s, std::uint64_t release_index) {
  const Scheduler::Span span = sched_.begin(TaskId::control);
  ControlInputs ci;
  ci.now_s = now_s;
  ci.position_m = in_.vehicle.position;
  ci.speed_mps = in_.vehicle.speed;
  ci.accel_mps2 = in_.vehicle.accel;
  ci.radar_valid = in_.radar.valid == dbc::RadarValid::kValid;
  ci.gap_m = in_.radar.gap;
  ci.gap_rate_mps = in_.radar.rel_speed;
  ci.beacon_received = in_.beacon_valid;
  if (in_.beacon_valid) {
    // docs/bus_protocol.md "V2V beacon age": sampled one period before its arrival tick.
    ci.beacon_age_s = now_s - in_.beacon_rx_s + period_ms_ / 1000.0 + opt_.beacon_nominal_latency_s;
    ci.pred_command_mps2 = in_.beacon.input;
    ci.pred_accel_mps2 = in_.beacon.accel;
  }
  last_out_ = app_.control_step(ci);
  send_speed_command();
  if (release_index % static_cast<std::uint64_t>(opt_.beacon_every_ticks) == 0) send_beacon();
  last_control_exec_ns_ = sched_.end(span);
  return last_control_exec_ns_;
}

void EcuNode::planning_task(bool run, double now_s) {
  const Scheduler::Span span = sched_.begin(TaskId::planning);
  // SPaT only after release: Hold ticks carry no simulated time to date a phase with.
  if (run) apply_spat(now_s);
  send_status();
  (void)sched_.end(span);
  // Once a second after release (the DBC's cycle time): the timing and stack diagnostics.
  if (run && ++diag_countdown_ >= kDiagEveryPlanningReleases) {
    diag_countdown_ = 0;
    send_diag();
  }
}

// SPaT of the calibrated lights → EcuApp::update_spat when one differs beyond the frame's
// resolution (spat_input.hpp) in kSpatConfirmSamples samples in a row; EcuApp then
// invalidates its cache and a leader re-plans.
void EcuNode::apply_spat(double now_s) {
  if (!in_.spat_fresh) return;
  in_.spat_fresh = false;
  const EcuCalibration& cal = app_.calibration();
  gw::model::SignalTiming lights[kMaxLights] = {};
  bool changed = false;
  for (int i = 0; i < cal.light_count && i < kMaxLights; ++i) {
    const auto k = static_cast<std::size_t>(i);
    lights[k] = cal.lights[k];
    if (!in_.spat[k].valid) continue;
    // Dated when it arrived: the time to change counts from then, not from this task's release.
    const gw::model::SignalTiming t = timing_from_spat(in_.spat[k], in_.spat_rx_s[k]);
    if (same_signal_timing(t, cal.lights[k])) {
      spat_agree_[k] = 0;
      continue;
    }
    if (spat_agree_[k] > 0 && same_signal_timing(t, spat_candidate_[k])) {
      ++spat_agree_[k];
    } else {
      spat_candidate_[k] = t;
      spat_agree_[k] = 1;
    }
    if (spat_agree_[k] >= kSpatConfirmSamples) {
      lights[k] = t;
      changed = true;
      spat_agree_[k] = 0;
    }
  }
  if (changed && app_.update_spat(lights, cal.light_count, now_s, in_.vehicle.position, in_.vehicle.speed)) {
    sat_inc(counters_.spat_changes);
  }
}

void EcuNode::dp_slices() {
  const int units = static_cast<int>(task_spec(TaskId::dp_slice).work_units);
  int n = 0;
  for (; sched_.may_run_slice(n); ++n) {
    const PlanPhase phase = app_.plan_phase();
    if (phase == PlanPhase::ready || phase == PlanPhase::failed || phase == PlanPhase::round) break;
    if (phase == PlanPhase::waiting_for_predecessor && !have_pred_) break;
    const Scheduler::Span span = sched_.begin(TaskId::dp_slice);
    (void)app_.plan_step(have_pred_ ? &pred_profile_ : nullptr, units);
    (void)sched_.end(span);
    // Real time: the DP may fill the period; plan-transfer CFs keep their STmin pace.
    if (opt_.mode == ScheduleMode::realtime) plan_tx_.sender().poll(local_time_us());
  }
  if (n > 0) {
    sat_inc(counters_.dp_releases);
    if (static_cast<std::uint32_t>(n) > counters_.dp_slices_max_per_release)
      counters_.dp_slices_max_per_release = static_cast<std::uint32_t>(n);
  }
}

std::uint64_t EcuNode::local_time_us() const {
  if (opt_.mode == ScheduleMode::realtime && clock_ != nullptr) return clock_->now_ns() / 1000U;
  return node_ticks_ * kBasePeriodUs;
}

std::uint32_t EcuNode::local_time_ms() const { return static_cast<std::uint32_t>(local_time_us() / 1000U); }

}  // namespace gw::fw

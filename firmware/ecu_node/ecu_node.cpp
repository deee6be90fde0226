// EcuNode: the releases — the task table's rows run by the scheduler, and the task bodies.
// The SimSync state (Hold / Run, tick gaps, late host ticks) is the SyncClient's
// (sync_client.hpp), frames in and out are in ecu_node_io.cpp, the ISO-TP plan transfer in
// plan_transfer.cpp.
#include "firmware/ecu_node/ecu_node.hpp"

namespace gw::fw {

EcuNode::EcuNode() : plan_(port_), decoder_(dbc::Node::ecu) {}

void EcuNode::init(const EcuCalibration& cal, hal::CanPort& port, hal::Clock& clock) {
  init(cal, port, clock, EcuNodeOptions{});
}

void EcuNode::init(const EcuCalibration& cal, hal::CanPort& port, hal::Clock& clock,
                   const EcuNodeOptions& opt) {
  port_.bind(&port);
  clock_ = &clock;
  opt_ = opt;
  if (opt_.beacon_every_ticks < 1) opt_.beacon_every_ticks = 1;
  plan_.init(clock.free_running(), opt_.plan_fd);
  app_.init(cal);
  secoc_rx_.init(opt_.secoc);
  if (opt_.secoc.enabled) (void)beacon_signer_.init(opt_.secoc.own);
  beacon_fv_ = secoc::FreshnessCounter{};
  decoder_ = FrameDecoder(dbc::Node::ecu);
  encoder_ = FrameEncoder();
  sched_.init(clock);
  state_ = {};
  input_latency_.clear();
  state_.sent_at_tick_done = port_.sent();
}

int EcuNode::step(std::uint64_t timeout_us) {
  hal::Release r;
  switch (clock_->wait_release(r, timeout_us)) {
    case hal::Wake::release:
      return service_release(r);
    case hal::Wake::frames:
      drain();
      return 0;
    case hal::Wake::none:
      break;
  }
  return 0;
}

void EcuNode::drain() {
  hal::CanFrame f;
  while (!state_.stop && port_.receive(f, 0) == hal::Status::ok) {
    if (handle_frame(f) && state_.sync.stop()) state_.stop = true;
  }
}

int EcuNode::service_release(const hal::Release& r) {
  drain();
  if (state_.stop) return 0;
  const SyncClient::ReleaseTick t = state_.sync.on_release();
  if (t.host_late) sched_.input_deadline_miss(TaskId::control);  // the host sync overrun
  static_cast<SyncCounters&>(state_.counters) = state_.sync.counters();
  run_tick(t.run, t.tick, r);
  return 1;
}

void EcuNode::run_tick(bool run, std::uint32_t tick, const hal::Release& release) {
  sat_inc(state_.counters.ticks);
  sat_inc(run ? state_.counters.run_ticks : state_.counters.hold_ticks);
  // Release number of the task table, as the clock counts them (hal/clock.hpp).
  const std::uint64_t release_index = release.index;
  state_.release_start_us = local_time_us();
  sched_.on_release(release_index, release.time_ns, run);
  const double now_s = static_cast<double>(tick) * state_.sync.period_s();
  if (state_.in.beacon_fresh) {
    state_.in.beacon_rx_s = now_s;
    state_.in.beacon_fresh = false;
  }
  for (int i = 0; i < kMaxLights; ++i) {
    if (!state_.in.spat_new[i]) continue;
    state_.in.spat_rx_s[i] = now_s;
    state_.in.spat_new[i] = false;
  }
  if (run && state_.counters.hold_ticks == 0 && state_.counters.restarts_without_plan == 0 && !ready()) {
    sat_inc(state_.counters.restarts_without_plan);
    app_.resume_in_run(now_s, state_.in.vehicle.position, state_.in.vehicle.speed, state_.in.vehicle.accel);
    plan_.skip_tx();  // the successor planned long ago: no table to send mid-run
  }
  // Hold: the standstill command stands in for the control task (not a task: it does not
  // touch the controller).
  if (!run) hold_command();
  state_.last_control_exec_ns = 0;
  sched_.run_release(tasks_, TaskRelease{release_index, run, now_s}, opt_.stacks);
  const std::uint64_t control_ns = state_.last_control_exec_ns;
  isotp_step();
  send_tick_done(tick, control_ns);
}

void EcuNode::control_task(const TaskRelease& r) {
  const double now_s = r.now_s;
  const Scheduler::Span span = sched_.begin(TaskId::control);
  ControlInputs ci;
  ci.now_s = now_s;
  ci.position_m = state_.in.vehicle.position;
  ci.speed_mps = state_.in.vehicle.speed;
  ci.accel_mps2 = state_.in.vehicle.accel;
  ci.radar_valid = state_.in.radar.valid == dbc::Valid::valid;
  ci.gap_m = state_.in.radar.gap;
  ci.gap_rate_mps = state_.in.radar.rel_speed;
  ci.beacon_received = state_.in.beacon_valid;
  if (state_.in.beacon_valid) {
    // docs/bus_protocol.md "V2V beacon age": sampled one period before its arrival tick.
    ci.beacon_age_s = now_s - state_.in.beacon_rx_s + state_.sync.period_s() + opt_.beacon_nominal_latency_s;
    ci.pred_command_mps2 = state_.in.beacon.input;
    ci.pred_accel_mps2 = state_.in.beacon.accel;
    ci.pred_position_valid = true;
    ci.pred_position_m = state_.in.beacon.position;
    ci.pred_speed_mps = state_.in.beacon.speed;
  }
  state_.last_out = app_.control_step(ci);
  send_speed_command();
  if (r.index % static_cast<std::uint64_t>(opt_.beacon_every_ticks) == 0) send_beacon();
  state_.last_control_exec_ns = sched_.end(span);
  // Timed at the span's end (the command and beacon are out), outside the measured span.
  if (state_.in.vehicle_pending) {
    const std::uint64_t sent_ns = clock_->monotonic_raw_ns();
    input_latency_.add(sent_ns > state_.in.vehicle_rx_raw_ns ? sent_ns - state_.in.vehicle_rx_raw_ns : 0U);
    state_.in.vehicle_pending = false;
  }
}

void EcuNode::planning_task(const TaskRelease& r) {
  const bool run = r.run;
  const Scheduler::Span span = sched_.begin(TaskId::planning);
  // SPaT only after release: Hold ticks carry no simulated time to date a phase with.
  if (run) apply_spat(r.now_s);
  send_status();
  (void)sched_.end(span);
  // Once a second after release (the DBC's cycle time): the timing and stack diagnostics.
  if (run && ++state_.diag_countdown >= kDiagEveryPlanningReleases) {
    state_.diag_countdown = 0;
    send_diag();
  }
  send_secoc_diag(run && state_.diag_countdown == 0);
}

// SPaT of the calibrated lights → EcuApp::update_spat when one differs beyond the frame's
// resolution (spat_input.hpp) in kSpatConfirmSamples samples in a row; EcuApp then
// invalidates its cache and a leader re-plans.
void EcuNode::apply_spat(double now_s) {
  if (!state_.in.spat_fresh) return;
  state_.in.spat_fresh = false;
  const EcuCalibration& cal = app_.calibration();
  RouteLights lights = cal.lights;
  bool changed = false;
  for (std::size_t k = 0; k < lights.size(); ++k) {
    if (!state_.in.spat[k].valid) continue;
    // Dated when it arrived: the time to change counts from then, not from this task's release.
    const gw::model::SignalTiming t = timing_from_spat(state_.in.spat[k], state_.in.spat_rx_s[k]);
    if (same_signal_timing(t, cal.lights[k])) {
      state_.spat_agree[k] = 0;
      continue;
    }
    if (state_.spat_agree[k] > 0 && same_signal_timing(t, state_.spat_candidate[k])) {
      ++state_.spat_agree[k];
    } else {
      state_.spat_candidate[k] = t;
      state_.spat_agree[k] = 1;
    }
    if (state_.spat_agree[k] >= kSpatConfirmSamples) {
      lights[k] = t;
      changed = true;
      state_.spat_agree[k] = 0;
    }
  }
  if (changed && app_.update_spat(lights, now_s, state_.in.vehicle.position, state_.in.vehicle.speed)) {
    sat_inc(state_.counters.spat_changes);
  }
}

void EcuNode::dp_slices(const TaskRelease&) {
  const int units = static_cast<int>(task_spec(TaskId::dp_slice).work_units);
  int n = 0;
  for (; sched_.may_run_slice(n); ++n) {
    const PlanPhase phase = app_.plan_phase();
    if (phase == PlanPhase::ready || phase == PlanPhase::failed || phase == PlanPhase::round) break;
    if (phase == PlanPhase::waiting_for_predecessor && plan_.predecessor() == nullptr) break;
    const Scheduler::Span span = sched_.begin(TaskId::dp_slice);
    (void)app_.plan_step(plan_.predecessor(), units);
    (void)sched_.end(span);
    // When time passes during the release (real time), the DP may fill the period; the
    // plan-transfer CFs keep their STmin pace meanwhile.
    if (local_time_us() != state_.release_start_us) poll_plan_tx();
  }
  if (n > 0) {
    sat_inc(state_.counters.dp_releases);
    if (static_cast<std::uint32_t>(n) > state_.counters.dp_slices_max_per_release)
      state_.counters.dp_slices_max_per_release = static_cast<std::uint32_t>(n);
  }
}

void EcuNode::poll_plan_tx() { plan_.poll(local_time_us()); }

// The ISO-TP and E2E time base: the clock's (lockstep: one base period per SimSync).
std::uint64_t EcuNode::local_time_us() const { return clock_ != nullptr ? clock_->now_ns() / 1000U : 0U; }

std::uint32_t EcuNode::local_time_ms() const { return static_cast<std::uint32_t>(local_time_us() / 1000U); }

}  // namespace gw::fw

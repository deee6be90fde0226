// EcuNode: frames in (decode, latch, ISO-TP to the plan transfer), frames out (encode with
// E2E, saturated into the DBC's limits). The releases are in ecu_node.cpp.
#include <type_traits>

#include "firmware/ecu_node/ecu_node.hpp"
#include "firmware/ecu_node/node_mode.hpp"
#include "firmware/ecu_node/node_signal.hpp"

namespace gw::fw {

namespace {

// A count into an integer signal: saturated at the signal's DBC maximum (max).
template <class T>
T sat_cast(std::uint64_t v, T max) {
  return static_cast<T>(v > max ? max : v);
}

}  // namespace

bool EcuNode::decode_frame(const hal::CanFrame& f) {
  bool is_sync = false;
  const DecodeResult r = decoder_.decode(f, local_time_ms(), [&](const auto& m) {
    using M = std::decay_t<decltype(m)>;
    if constexpr (std::is_same_v<M, dbc::SimSync>) {
      state_.sync.on_sync(m);
      is_sync = true;
    } else if constexpr (std::is_same_v<M, dbc::VehicleState>) {
      state_.in.vehicle = m;
      state_.in.vehicle_pending = true;
      state_.in.vehicle_rx_raw_ns = clock_->monotonic_raw_ns();
    } else if constexpr (std::is_same_v<M, dbc::Radar>) {
      state_.in.radar = m;
    } else if constexpr (std::is_same_v<M, dbc::V2vBeaconRx>) {
      state_.in.beacon = m;
      state_.in.beacon_valid = true;
      state_.in.beacon_fresh = true;
      sat_inc(state_.counters.beacons_received);
    } else if constexpr (std::is_same_v<M, dbc::PlatoonRoundRx>) {
      platoon_round_rx(m);
    } else if constexpr (std::is_same_v<M, dbc::PlatoonReportRx>) {
      platoon_report_rx(m);
    }
    if constexpr (dbc::SpatLightFamily<M>::kMember) {  // SpatLight0..7: light = member number
      const std::size_t k = dbc::SpatLightFamily<M>::kNumber;
      if (k < static_cast<std::size_t>(kMaxLights)) {
        const dbc::SpatLight0 light = dbc::to_spat_light0(m);
        SpatSample& sp = state_.in.spat[k];
        sp.valid = true;
        sp.green = light.phase == dbc::Phase::green;
        sp.time_to_change_s = light.time_to_change;
        sp.stop_line_m = light.stop_line_position;
        sp.green_s = light.green_duration;
        sp.red_s = light.red_duration;
        state_.in.spat_fresh = true;
        state_.in.spat_new[k] = true;  // dated with this tick's time in run_tick
      }
    }
  });
  if (r.accepted && r.iso_tp) {
    // Handled in the release's ISO-TP step, after the control TX (docs/bus_protocol.md order).
    plan_.queue(f);
  }
  return r.accepted && is_sync;
}

template <class Msg>
void EcuNode::send(const Msg& m) {
  hal::CanFrame f;
  if (encoder_.encode(m, f) != dbc::Status::ok || port_.send(f) != hal::Status::ok) {
    sat_inc(state_.counters.tx_failures);
  }
}
// The platoon frames are sent from ecu_node_platoon.cpp.
template void EcuNode::send<dbc::PlatoonRoundTx>(const dbc::PlatoonRoundTx&);
template void EcuNode::send<dbc::PlatoonReportTx>(const dbc::PlatoonReportTx&);

void EcuNode::send_speed_command() {
  dbc::SpeedCommand m;
  // The mode of the control step that computed the command.
  m.mode = node_mode(app_.plan_phase(), app_.recovering(), state_.last_out.mode, state_.last_out.cacc_mode);
  m.target_speed = state_.last_out.target_speed_mps;
  m.desired_accel = state_.last_out.command_mps2;
  send(dbc::saturated(m));
}

// Before release (Hold): the plant holds anyway; the command says "standstill" without
// stepping the controller, so its state at release does not depend on how long planning took.
void EcuNode::hold_command() {
  state_.in.vehicle_pending = false;  // a standstill command does not use the state
  dbc::SpeedCommand m;
  m.mode = not_ready_mode(app_.plan_phase());
  m.target_speed = 0.0;
  m.desired_accel = app_.calibration().vehicle.accel_min_mps2;
  send(dbc::saturated(m));
}

// The role as it stands now (the last control step's CACC mode): EcuStatus and the beacon.
dbc::Mode EcuNode::current_mode() const {
  return node_mode(app_.plan_phase(), app_.recovering(), app_.drive_mode(), state_.last_out.cacc_mode);
}

void EcuNode::send_beacon() {
  dbc::V2vBeaconTx m;
  m.role = beacon_role(current_mode());
  m.plan_id = static_cast<std::uint8_t>(app_.plan_id() & 0x0FU);  // 4-bit plan counter
  m.input = state_.last_out.command_mps2;
  m.accel = state_.in.vehicle.accel;
  m.speed = state_.in.vehicle.speed;
  m.position = state_.in.vehicle.position;
  send_secured_beacon(dbc::saturated(m));
}

void EcuNode::send_status() {
  dbc::EcuStatus m;
  m.mode = current_mode();
  // Paper §3.3: a condition is "met" when following would violate it (the new-leader triggers).
  const RoleDecision& d = app_.decision();
  m.condition1 = d.condition1_ok ? dbc::Condition1::not_met : dbc::Condition1::met;
  m.condition2 = d.condition2_ok ? dbc::Condition2::not_met : dbc::Condition2::met;
  m.node_id = node_id<dbc::EcuStatus>(app_.calibration().node_index);
  m.task_load = opt_.measured_fields_on_bus ? sched_.load_percent() : 0.0;
  std::uint64_t misses = 0;
  for (const TaskSpec& t : kTaskTable) misses += sched_.stats(t.id).deadline_misses;
  m.deadline_misses = sat_cast(opt_.measured_fields_on_bus ? misses : 0U, dbc::EcuStatus::kDeadlineMissesMax);
  m.e2e_errors = sat_cast(decoder_.e2e_error_total(), dbc::EcuStatus::kE2eErrorsMax);
  m.rx_drops = sat_cast(decoder_.total_drops(), dbc::EcuStatus::kRxDropsMax);
  send(dbc::saturated(m));
}

void EcuNode::send_diag() {
  dbc::EcuDiag m;
  m.node_id = node_id<dbc::EcuDiag>(app_.calibration().node_index);
  std::size_t hwm = 0;
  std::uint64_t own_overruns = 0;
  for (std::size_t i = 0; i < kTaskCount; ++i) {
    const std::size_t mark = opt_.stacks != nullptr ? opt_.stacks->high_water(i) : 0;  // one scan per task
    if (mark > hwm) hwm = mark;
    own_overruns += sched_.stats(kTaskTable[i].id).overruns_clean();
  }
  const bool measured = opt_.measured_fields_on_bus;
  m.control_max_exec = sat_cast(measured ? sched_.stats(TaskId::control).max_ns / 1000U : 0U, dbc::EcuDiag::kControlMaxExecMax);
  m.dp_slice_max_exec =
      sat_cast(measured ? sched_.stats(TaskId::dp_slice).max_ns / 1000U : 0U, dbc::EcuDiag::kDpSliceMaxExecMax);
  m.stack_hwm_max = sat_cast(measured ? hwm : 0U, dbc::EcuDiag::kStackHwmMaxMax);
  m.own_overruns = sat_cast(measured ? own_overruns : 0U, dbc::EcuDiag::kOwnOverrunsMax);
  send(m);
}

void EcuNode::send_tick_done(std::uint32_t tick, std::uint64_t control_exec_ns) {
  if (!opt_.measured_fields_on_bus) control_exec_ns = 0;
  dbc::EcuTickDone m;
  m.tick = tick;
  m.node_id = node_id<dbc::EcuTickDone>(app_.calibration().node_index);
  m.control_exec_time = sat_cast(control_exec_ns / 1000U, dbc::EcuTickDone::kControlExecTimeMax);
  m.overrun = control_exec_ns > std::uint64_t{task_spec(TaskId::control).budget_us} * 1000U
                  ? dbc::Overrun::overrun
                  : dbc::Overrun::in_time;
  m.frames_sent = sat_cast(std::uint64_t{port_.sent() - state_.sent_at_tick_done}, dbc::EcuTickDone::kFramesSentMax);
  send(m);
  state_.sent_at_tick_done = port_.sent();
}

// The plan transfer's step, and its counters carried on in the node's.
void EcuNode::isotp_step() {
  // In the platoon leader plan's rounds EcuNode sends each round's table (platoon_tx), and
  // a later round's table from the predecessor goes to EcuApp.
  const bool platoon = app_.calibration().leader_plan == LeaderPlan::platoon;
  if (plan_.step(local_time_us(), app_, !platoon)) app_.on_round_table();
  if (platoon) platoon_tx();
  static_cast<PlanTransferCounters&>(state_.counters) = plan_.counters();
}

}  // namespace gw::fw

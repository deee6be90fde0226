// EcuNode: frames in (decode, latch, queue ISO-TP), frames out (encode with E2E), and the
// ISO-TP plan transfer. The tick itself is in ecu_node.cpp.
#include <type_traits>

#include "firmware/ecu_node/ecu_node.hpp"
#include "firmware/app/profile_table.hpp"

namespace gw::fw {

namespace {

double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

template <class T>
T sat_cast(std::uint64_t v, std::uint64_t max) {
  return static_cast<T>(v > max ? max : v);
}

}  // namespace

bool EcuNode::handle_frame(const hal::CanFrame& f) {
  sat_inc(frames_received_);
  bool is_sync = false;
  const DecodeResult r = decoder_.decode(f, local_time_ms(), [&](const auto& m) {
    using M = std::decay_t<decltype(m)>;
    if constexpr (std::is_same_v<M, dbc::SimSync>) {
      in_.sync = m;
      in_.sync_seen = true;
      period_ms_ = m.period_ms;
      is_sync = true;
    } else if constexpr (std::is_same_v<M, dbc::VehicleState>) {
      in_.vehicle = m;
    } else if constexpr (std::is_same_v<M, dbc::Radar>) {
      in_.radar = m;
    } else if constexpr (std::is_same_v<M, dbc::V2vBeaconRx>) {
      in_.beacon = m;
      in_.beacon_valid = true;
      in_.beacon_fresh = true;
      sat_inc(counters_.beacons_received);
    } else if constexpr (std::is_same_v<M, dbc::PlatoonRoundRx>) {
      platoon_round_rx(m);
    } else if constexpr (std::is_same_v<M, dbc::PlatoonReportRx>) {
      platoon_report_rx(m);
    }
    if constexpr (requires { m.time_to_change; m.stop_line_position; }) {  // SpatLight0..7
      const std::uint32_t k = M::kId - dbc::SpatLight0::kId;
      if (k < static_cast<std::uint32_t>(kMaxLights)) {
        SpatSample& sp = in_.spat[k];
        sp.valid = true;
        sp.green = static_cast<int>(m.phase) == 1;  // VAL_ 1 "Green"
        sp.time_to_change_s = m.time_to_change;
        sp.stop_line_m = m.stop_line_position;
        sp.green_s = m.green_duration;
        sp.red_s = m.red_duration;
        in_.spat_fresh = true;
        in_.spat_new[k] = true;  // dated with this tick's time in run_tick
      }
    }
  });
  if (r.accepted && r.iso_tp) {
    // Handled in the tick's ISO-TP step, after the control TX (docs/bus_protocol.md order).
    if (isotp_queued_ < kIsoTpQueueCapacity) {
      isotp_queue_[isotp_queued_++] = f;
    } else {
      sat_inc(counters_.isotp_queue_overflows);
    }
  }
  return r.accepted && is_sync;
}

template <class Msg>
void EcuNode::send(const Msg& m) {
  hal::CanFrame f;
  if (encoder_.encode(m, f) != dbc::Status::kOk || port_.send(f) != hal::Status::kOk) {
    sat_inc(counters_.tx_failures);
  }
}
// The platoon frames are sent from ecu_node_platoon.cpp.
template void EcuNode::send<dbc::PlatoonRoundTx>(const dbc::PlatoonRoundTx&);
template void EcuNode::send<dbc::PlatoonReportTx>(const dbc::PlatoonReportTx&);

void EcuNode::send_speed_command() {
  dbc::SpeedCommand m;
  if (last_out_.mode == DriveMode::leader) {
    m.mode = dbc::SpeedCommandMode::kDpTracking;
  } else {
    m.mode = last_out_.cacc_mode == CaccMode::acc ? dbc::SpeedCommandMode::kAcc : dbc::SpeedCommandMode::kCacc;
  }
  if (app_.plan_phase() != PlanPhase::ready) {
    m.mode = app_.plan_phase() == PlanPhase::failed ? dbc::SpeedCommandMode::kSafeStop
                                                    : dbc::SpeedCommandMode::kStandby;
  }
  m.target_speed = clampd(last_out_.target_speed_mps, 0.0, 40.95);
  m.desired_accel = clampd(last_out_.command_mps2, -8.0, 8.0);
  send(m);
}

// Before release (Hold): the plant holds anyway; the command says "standstill" without
// stepping the controller, so its state at release does not depend on how long planning took.
void EcuNode::hold_command() {
  dbc::SpeedCommand m;
  m.mode = app_.plan_phase() == PlanPhase::failed ? dbc::SpeedCommandMode::kSafeStop : dbc::SpeedCommandMode::kStandby;
  m.target_speed = 0.0;
  m.desired_accel = clampd(app_.calibration().vehicle.accel_min_mps2, -8.0, 8.0);
  send(m);
}

void EcuNode::send_beacon() {
  dbc::V2vBeaconTx m;
  if (app_.plan_phase() != PlanPhase::ready) {
    m.role = dbc::V2vBeaconTxRole::kStandby;
  } else if (app_.drive_mode() == DriveMode::leader) {
    m.role = dbc::V2vBeaconTxRole::kLeader;
  } else {
    m.role = last_out_.cacc_mode == CaccMode::acc ? dbc::V2vBeaconTxRole::kAccFallback : dbc::V2vBeaconTxRole::kFollower;
  }
  m.plan_id = static_cast<std::uint8_t>(app_.plan_id() & 0x0FU);
  m.input = clampd(last_out_.command_mps2, -5.0, 5.0);
  m.accel = clampd(in_.vehicle.accel, -5.0, 5.0);
  m.speed = clampd(in_.vehicle.speed, 0.0, 40.94);
  m.position = clampd(in_.vehicle.position, -200.0, 6353.5);
  send(m);
}

void EcuNode::send_status() {
  dbc::EcuStatus m;
  const PlanPhase phase = app_.plan_phase();
  if (phase == PlanPhase::failed) {
    m.mode = dbc::EcuStatusMode::kSafeStop;
  } else if (phase != PlanPhase::ready && app_.recovering()) {
    m.mode = dbc::EcuStatusMode::kAcc;  // restarted initial leader stopping while it re-plans
  } else if (phase != PlanPhase::ready) {
    m.mode = dbc::EcuStatusMode::kStandby;
  } else if (app_.drive_mode() == DriveMode::leader) {
    m.mode = dbc::EcuStatusMode::kDpTracking;
  } else {
    m.mode = last_out_.cacc_mode == CaccMode::acc ? dbc::EcuStatusMode::kAcc : dbc::EcuStatusMode::kCacc;
  }
  // Paper §3.3: a condition is "met" when following would violate it (the new-leader triggers).
  const RoleDecision& d = app_.decision();
  m.condition1 = d.condition1_ok ? dbc::EcuStatusCondition1::kNotMet : dbc::EcuStatusCondition1::kMet;
  m.condition2 = d.condition2_ok ? dbc::EcuStatusCondition2::kNotMet : dbc::EcuStatusCondition2::kMet;
  const int node = app_.calibration().node_index;
  m.node_id = static_cast<std::uint8_t>(node < 0 ? 0 : (node > 254 ? 254 : node));
  m.task_load = opt_.measured_fields_on_bus ? clampd(sched_.load_percent(), 0.0, 127.5) : 0.0;
  std::uint64_t misses = 0;
  for (std::size_t i = 0; i < kTaskCount; ++i) misses += sched_.stats(static_cast<TaskId>(i)).deadline_misses;
  m.deadline_misses = sat_cast<std::uint16_t>(opt_.measured_fields_on_bus ? misses : 0U, 65535U);
  m.e2e_errors = sat_cast<std::uint16_t>(decoder_.e2e_error_total(), 65535U);
  m.rx_drops = sat_cast<std::uint8_t>(decoder_.total_drops(), 255U);
  send(m);
}

void EcuNode::send_diag() {
  dbc::EcuDiag m;
  const int node = app_.calibration().node_index;
  m.node_id = static_cast<std::uint8_t>(node < 0 ? 0 : (node > 254 ? 254 : node));
  std::size_t hwm = 0;
  std::uint64_t own_overruns = 0;
  for (std::size_t i = 0; i < kTaskCount; ++i) {
    if (opt_.stacks != nullptr && opt_.stacks->high_water(i) > hwm) hwm = opt_.stacks->high_water(i);
    own_overruns += sched_.stats(static_cast<TaskId>(i)).overruns_clean();
  }
  const bool measured = opt_.measured_fields_on_bus;
  m.control_max_exec = sat_cast<std::uint16_t>(measured ? sched_.stats(TaskId::control).max_ns / 1000U : 0U, 65535U);
  m.dp_slice_max_exec = sat_cast<std::uint16_t>(measured ? sched_.stats(TaskId::dp_slice).max_ns / 1000U : 0U, 65535U);
  m.stack_hwm_max = sat_cast<std::uint16_t>(measured ? hwm : 0U, 65535U);
  m.own_overruns = sat_cast<std::uint8_t>(measured ? own_overruns : 0U, 255U);
  send(m);
}

void EcuNode::send_tick_done(std::uint32_t tick, std::uint64_t control_exec_ns) {
  if (!opt_.measured_fields_on_bus) control_exec_ns = 0;
  dbc::EcuTickDone m;
  m.tick = tick;
  const int node = app_.calibration().node_index;
  m.node_id = static_cast<std::uint8_t>(node < 0 ? 0 : (node > 254 ? 254 : node));
  m.control_exec_time = sat_cast<std::uint16_t>(control_exec_ns / 1000U, 65535U);
  m.overrun = control_exec_ns > std::uint64_t{task_spec(TaskId::control).budget_us} * 1000U
                  ? dbc::EcuTickDoneOverrun::kOverrun
                  : dbc::EcuTickDoneOverrun::kInTime;
  m.frames_sent = sat_cast<std::uint8_t>(port_.sent() - sent_at_tick_done_, 127U);
  send(m);
  sent_at_tick_done_ = port_.sent();
}

// ---- ISO-TP plan transfer -------------------------------------------------------------------

void EcuNode::isotp_step() {
  const std::uint64_t now = local_time_us();
  bool fc_polled = false;
  for (std::size_t i = 0; i < isotp_queued_; ++i) {
    const hal::CanFrame& f = isotp_queue_[i];
    if (f.id == dbc::IsoTpPlanRx::kId) {
      (void)plan_rx_.on_frame(f, now);
    } else if (f.id == dbc::IsoTpPlanTxFc::kId) {
      // A CTS makes the sender poll at once (up to kPlanCfPerTick CFs): no second poll then.
      fc_polled = plan_tx_.on_frame(f, now) || fc_polled;
    }
  }
  isotp_queued_ = 0;
  plan_rx_.receiver().poll(now);
  const isotp::ReceiverStats& rs = plan_rx_.receiver().stats();
  const std::uint32_t aborts = rs.timeouts_cr + rs.wrong_sn + rs.unexpected_pdu + rs.overflows + rs.wft_overruns;
  if (aborts != rx_abort_total_) {
    counters_.plan_rx_isotp_errors += aborts - rx_abort_total_;
    rx_abort_total_ = aborts;
  }
  if (plan_rx_.receiver().has_message()) on_plan_received();
  if (app_.calibration().leader_plan == LeaderPlan::platoon) {
    platoon_tx();
  } else if (!plan_tx_started_ && app_.plan_phase() == PlanPhase::ready) {
    start_plan_tx();
  }
  if (!fc_polled) plan_tx_.sender().poll(now);
  if (plan_tx_busy_ && !plan_tx_.sender().busy()) {
    plan_tx_busy_ = false;
    counters_.last_plan_tx_result = plan_tx_.sender().result();
    sat_inc(counters_.last_plan_tx_result == isotp::Result::kOk ? counters_.plan_tx_ok : counters_.plan_tx_failed);
  }
}

// The predecessor's table: CRC-checked by deserialize. A bad one is counted and dropped; the
// node keeps waiting (EcuStatus stays Standby) and the host's planning-phase timeout names it
// (docs/bus_protocol.md "Plan transfer"). Only the first good table is used: EcuApp decides
// its role once.
void EcuNode::on_plan_received() {
  const TableError e = table_.deserialize(plan_rx_.receiver().data(), plan_rx_.receiver().size());
  plan_rx_.receiver().release(local_time_us());
  if (e != TableError::kOk) {
    counters_.last_table_error = e;
    sat_inc(counters_.plan_rx_bad);
    return;
  }
  // Only the first good table is used, except in the platoon leader plan's rounds.
  if (have_pred_ && !app_.platoon().in_round) return;
  const bool later_round = have_pred_;
  if (table_.count() < 2) {  // nothing a follower could predict on
    counters_.last_table_error = TableError::kEmpty;
    sat_inc(counters_.plan_rx_bad);
    return;
  }
  // The same conversion the in-process run uses (firmware/app/profile_table.hpp): both see
  // exactly the numbers of the predecessor's fixed-point table.
  profile_from_table(table_, pred_profile_);
  have_pred_ = true;
  sat_inc(counters_.plan_rx_ok);
  if (later_round) app_.on_round_table();
}

// The table EcuApp publishes for its successor (a leader's DP plan from the trajectory cache,
// a follower's predicted profile), serialised as it is.
void EcuNode::start_plan_tx() {
  plan_tx_started_ = true;
  std::size_t written = 0;
  const TrajectoryTable* t = app_.active_table();
  const TableError e = t != nullptr ? t->serialize(plan_tx_buf_, sizeof(plan_tx_buf_), &written) : TableError::kEmpty;
  if (e != TableError::kOk) {
    counters_.last_table_error = e;
    sat_inc(counters_.plan_tx_failed);
    return;
  }
  if (plan_tx_.sender().start(plan_tx_buf_, static_cast<std::uint32_t>(written), local_time_us())) {
    plan_tx_busy_ = true;
    sat_inc(counters_.plan_tx_started);
  } else {
    sat_inc(counters_.plan_tx_failed);
  }
}

}  // namespace gw::fw

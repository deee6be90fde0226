#include "firmware/app/ecu_app.hpp"

#include <array>

namespace gw::fw {

void EcuApp::init(const EcuCalibration& cal) {
  cal_ = cal;
  map_.fill(cal.vehicle.motor);
  cacc_ = CaccController(cal.cacc);
  cacc_.reset(0.0, true);  // released from standstill: full CACC headway at once
  tracker_ = TrajectoryTracker(cal.tracker);
  decision_ = RoleDecision{};
  phase_ = PlanPhase::waiting_for_predecessor;
  if (cal.node_index == 1) {
    decision_.leader = true;
    decision_.reason = RoleReason::initial;
    start_dp();
  }
}

void EcuApp::start_dp() {
  PlanningProblem p{};
  p.route_length_m = cal_.route_length_m;
  p.ds_m = cal_.ds_m;
  p.speed_limit_mps = cal_.speed_limit_mps;
  p.grade_rad = cal_.grade_rad;
  p.t_max_s = cal_.t_max_s;
  // The planner sees each green window shrunk by the margin at both ends.
  for (int i = 0; i < cal_.light_count; ++i) {
    const auto u = static_cast<unsigned>(i);
    p.lights[u] = shrink_green(cal_.lights[u], cal_.green_margin_s);
  }
  p.light_count = cal_.light_count;
  p.weights = cal_.weights;
  p.vehicle = cal_.vehicle;
  p.motor_map = &map_;
  p.recuperation = cal_.recuperation;
  p.s0_m = cal_.s0_m;
  p.v0_mps = 0.0;
  p.t0_s = 0.0;
  p.a_min_mps2 = cal_.vehicle.accel_min_mps2;
  p.a_max_mps2 = cal_.vehicle.accel_max_mps2;
  p.velocity_step_mps = cal_.velocity_step_mps;
  planner_.start(p);
  phase_ = PlanPhase::planning;
}

PlanPhase EcuApp::plan_step(const MotionProfile* predecessor, int work_units) {
  if (phase_ == PlanPhase::waiting_for_predecessor) {
    if (predecessor == nullptr) return phase_;
    PredictionSetup s;
    s.vehicle = &cal_.vehicle;
    s.motor_map = &map_;
    s.recuperation = cal_.recuperation;
    s.grade_rad = cal_.grade_rad;
    s.cacc = cal_.cacc;
    s.predecessor_length_m = cal_.predecessor_length_m;
    s.s0_m = cal_.s0_m;
    s.route_end_m = cal_.route_length_m;
    s.t_max_s = cal_.t_max_s;
    s.ds_m = cal_.ds_m;
    s.lights = cal_.lights.data();
    s.light_count = cal_.light_count;
    prediction_ = predict_following(s, *predecessor, own_);
    std::array<gw::model::SignalTiming, kMaxLights> judged{};
    for (int i = 0; i < cal_.light_count; ++i) {
      const auto u = static_cast<unsigned>(i);
      judged[u] = shrink_green(cal_.lights[u], cal_.green_margin_s);
    }
    decision_ = decide_role(prediction_, judged.data(), cal_.light_count, cal_.condition2_min_avg_motor_eff);
    if (!decision_.leader) {
      ++plan_id_;
      phase_ = PlanPhase::ready;
      return phase_;
    }
    start_dp();
    return phase_;
  }
  if (phase_ == PlanPhase::planning) {
    if (planner_.advance(work_units) == SolveState::kDone) {
      const PlanResult& r = planner_.result();
      if (r.status == PlanStatus::kInvalidProblem || r.point_count < 2) {
        phase_ = PlanPhase::failed;
      } else {
        profile_from_plan(r, own_);
        ++plan_id_;
        phase_ = PlanPhase::ready;
      }
    }
  }
  return phase_;
}

TrackerReference EcuApp::reference_at(double position_m) const {
  TrackerReference ref;
  if (own_.point_count < 2) return ref;
  double x = (position_m - own_.s0_m) / own_.ds_m;
  if (x < 0.0) x = 0.0;
  const double last = own_.point_count - 1;
  if (x >= last) {
    const auto k = static_cast<unsigned>(own_.point_count - 1);
    return {own_.v_mps[k], own_.t_s[k] + (position_m - own_.end_position()) / (own_.v_mps[k] > 0.1 ? own_.v_mps[k] : 0.1),
            0.0};
  }
  const auto k = static_cast<unsigned>(x);
  const double f = x - k;
  ref.speed_mps = own_.v_mps[k] + f * (own_.v_mps[k + 1] - own_.v_mps[k]);
  ref.time_s = own_.t_s[k] + f * (own_.t_s[k + 1] - own_.t_s[k]);
  ref.accel_mps2 = own_.a_mps2[k];
  return ref;
}

ControlOutputs EcuApp::control_step(const ControlInputs& in) {
  ControlOutputs out;
  // The CACC runs in every mode so that its filter state is always current: a leader's safety
  // limit and a hand-over to following are then bumpless.
  CaccInputs ci;
  ci.gap_m = in.radar_valid ? in.gap_m : 1e6;
  ci.gap_rate_mps = in.radar_valid ? in.gap_rate_mps : 0.0;
  ci.speed_mps = in.speed_mps;
  ci.accel_mps2 = in.accel_mps2;
  ci.beacon_received = in.beacon_received;
  ci.beacon_age_s = in.beacon_age_s;
  ci.pred_command_mps2 = in.pred_command_mps2;
  ci.pred_accel_mps2 = in.pred_accel_mps2;
  const CaccOutput c = cacc_.step(ci);
  out.cacc_mode = c.mode;
  if (phase_ != PlanPhase::ready) {
    // Not released yet: hold at standstill.
    out.command_mps2 = cal_.vehicle.accel_min_mps2;
    out.target_speed_mps = 0.0;
    cacc_.reset(0.0, true);
    return out;
  }
  if (drive_mode() == DriveMode::follower) {
    out.mode = DriveMode::follower;
    out.command_mps2 = c.command_mps2;
    out.target_speed_mps = in.speed_mps + c.command_mps2 * cal_.cacc.period_s;
    return out;
  }
  out.mode = DriveMode::leader;
  const TrackerReference ref = reference_at(in.position_m);
  const TrackerOutput t = tracker_.step(ref, in.speed_mps, in.now_s);
  out.command_mps2 = t.command_mps2;
  out.target_speed_mps = ref.speed_mps;
  if (in.radar_valid && c.command_mps2 < out.command_mps2) {
    out.command_mps2 = c.command_mps2;
    out.safety_override = true;
  }
  return out;
}

}  // namespace gw::fw

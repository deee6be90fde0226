#include "firmware/app/ecu_app.hpp"

#include <array>

#include "firmware/planner/route_grid.hpp"
#include "firmware/strategy/min_arrival.hpp"

namespace gw::fw {

void EcuApp::init(const EcuCalibration& cal) {
  cal_ = cal;
  map_.fill(cal.vehicle.motor);
  cacc_ = CaccController(cal.cacc);
  cacc_.reset(0.0, true);  // released from standstill: full CACC headway at once
  tracker_ = TrajectoryTracker(cal.tracker);
  decision_ = RoleDecision{};
  phase_ = PlanPhase::waiting_for_predecessor;
  predicting_ = false;
  active_ = nullptr;
  recovering_ = false;
  lag_replans_ = 0;
  spat_replans_ = 0;
  spat_guard_ticks_ = 0;
  gap_guard_ticks_ = 0;
  leader_switches_ = 0;
  spat_guarded_ = {};
  spat_guard_until_plan_ = false;
  midrun_plan_ = false;
  radar_seen_ = false;
  radar_was_lost_ = false;
  radar_lost_since_plan_ = false;
  ahead_accel_.reset();
  partner_.reset();
  t_min_count_ = 0;
  light_t_min_.clear();
  leader_ref_valid_ = false;
  platoon_ = PlatoonState{};
  table_seq_ = 0;
  window_lag_ = {};
  if (cal.node_index == 1) {
    decision_.leader = true;
    decision_.reason = RoleReason::initial;
    start_dp(cal.s0_m, 0.0, 0.0);
  }
}

void EcuApp::start_dp(double s0_m, double v0_mps, double t0_s) {
  dp_started_s_ = t0_s;
  PlanningProblem& p = problem_;
  p = PlanningProblem{};
  p.route_length_m = cal_.route_length_m;
  p.ds_m = cal_.ds_m;
  p.speed_limit_mps = cal_.speed_limit_mps;
  p.grade_rad = cal_.grade_rad;
  p.t_max_s = cal_.t_max_s;
  // The planner sees each green window shrunk by the margin at both ends, and in platoon
  // rounds also by its tail's lag at the end (platoon_window.hpp; 0 in the paper's plan).
  for (std::size_t i = 0; i < cal_.lights.size(); ++i)
    (void)p.lights.push_back(tighten_green(shrink_green(cal_.lights[i], cal_.green_margin_s), window_lag_[i]));
  p.weights = cal_.weights;
  p.vehicle = cal_.vehicle;
  p.motor_map = &map_;
  p.recuperation = cal_.recuperation;
  p.s0_m = s0_m;
  p.v0_mps = v0_mps;
  p.t0_s = t0_s;
  p.a_min_mps2 = cal_.vehicle.accel_min_mps2;
  p.a_max_mps2 = cal_.vehicle.accel_max_mps2;
  p.velocity_step_mps = cal_.velocity_step_mps;
  if (!light_t_min_.empty()) {
    // A new leader's bounds sit at the stop lines of this plan's own grid (point k at
    // s0 + k·ds), which a plan from further along the route (SPaT change, lag re-plan) shifts.
    t_min_count_ = 0;
    for (std::size_t i = 0; i < light_t_min_.size(); ++i) {
      const int k = light_point_index(cal_.lights[i].position_m, s0_m, cal_.ds_m);
      if (k < 1 || k > kMaxSteps) continue;
      for (; t_min_count_ <= k; ++t_min_count_) t_min_[static_cast<unsigned>(t_min_count_)] = -1e300;
      t_min_[static_cast<unsigned>(k)] = light_t_min_[i];
    }
    if (t_min_count_ > 0) {
      p.t_min_s = t_min_.data();
      p.t_min_count = t_min_count_;
    }
  }
  key_ = make_plan_key(p, cal_.departure_bucket_s);
  // Platoon rounds re-plan for new windows and need the solve itself (arrivals, cost).
  const TrajectoryTable* hit = bypass_cache_ ? nullptr : cache_.find(key_);
  bypass_cache_ = false;
  if (hit != nullptr) {
    // Same vehicle, route, SPaT, weights and departure bucket: the stored solution is the answer.
    set_active(hit);
    ++plan_id_;
    phase_ = PlanPhase::ready;
    return;
  }
  planner_.start(p);
  phase_ = PlanPhase::planning;
}

void EcuApp::publish_profile() {
  ++plan_id_;
  ++table_seq_;
  if (decision_.leader) {
    TrajectoryTable* slot = cache_.insert(key_);
    slot->assign(own_.s0_m, own_.ds_m, own_.point_count, own_.v_mps.data(), own_.t_s.data(), own_.a_mps2.data(),
                 static_cast<std::uint8_t>(planner_.result().status));
    set_active(slot);
  } else {
    predicted_table_.assign(own_.s0_m, own_.ds_m, own_.point_count, own_.v_mps.data(), own_.t_s.data(),
                            own_.a_mps2.data(), 0);
    set_active(&predicted_table_);
  }
  phase_ = PlanPhase::ready;
}

void EcuApp::set_active(const TrajectoryTable* table) {
  active_ = table;
  // The plan's time at each stop line, for the stop-line guard: fixed for a plan.
  for (std::size_t i = 0; i < cal_.lights.size(); ++i) plan_light_t_[i] = reference_at(cal_.lights[i].position_m).time_s;
}

bool EcuApp::update_spat(const RouteLights& lights, double now_s, double position_m, double speed_mps) {
  const auto same = [](const gw::model::SignalTiming& a, const gw::model::SignalTiming& b) {
    return a.position_m == b.position_m && a.green_s == b.green_s && a.red_s == b.red_s && a.offset_s == b.offset_s;
  };
  bool changed = lights.size() != cal_.lights.size();
  for (std::size_t i = 0; !changed && i < lights.size(); ++i) changed = !same(lights[i], cal_.lights[i]);
  if (!changed) return false;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const bool differs = i >= cal_.lights.size() || !same(lights[i], cal_.lights[i]);
    if (differs && position_m < lights[i].position_m) spat_guarded_[i] = true;
  }
  cal_.lights = lights;
  PlanningProblem probe = problem_;
  probe.lights.clear();
  for (std::size_t i = 0; i < lights.size(); ++i)
    (void)probe.lights.push_back(tighten_green(shrink_green(lights[i], cal_.green_margin_s), window_lag_[i]));
  cache_.invalidate_spat(spat_hash(probe));
  // A leader driving on a plan, or re-planning mid-run for the old lights (lag, restart),
  // plans again from here for the new ones.
  if (decision_.leader && (phase_ == PlanPhase::ready || (phase_ == PlanPhase::planning && midrun_plan_))) {
    if (spat_replans_ < UINT32_MAX) ++spat_replans_;
    // The initial leader's new plan is made for the new timing: once it is ready, the
    // changed lights need no guard (a leader with a predecessor keeps it: its spacing limit
    // may still hold it back past its green).
    spat_guard_until_plan_ = cal_.node_index == 1;
    midrun_plan_ = true;
    start_dp(position_m, speed_mps, now_s);
  }
  return true;
}

void EcuApp::resume_in_run(double now_s, double position_m, double speed_mps, double accel_mps2) {
  recovering_ = true;
  cacc_.reset(accel_mps2, speed_mps < 0.1);  // ACC headway first, bumpless from the plant's a
  light_t_min_.clear();
  if (cal_.node_index == 1) {
    decision_ = RoleDecision{};
    decision_.leader = true;
    decision_.reason = RoleReason::initial;
    if (position_m >= cal_.route_length_m) {
      // Past the route end there is nothing to plan: it stops gently and stands, as while a
      // re-plan is under way (no DP is started, so none finishes).
      phase_ = PlanPhase::waiting_for_predecessor;
      return;
    }
    midrun_plan_ = true;
    start_dp(position_m, speed_mps, now_s);
    return;
  }
  // A follower needs no table of its own to follow; its successor already has the prediction
  // it planned with.
  decision_ = RoleDecision{};
  own_ = MotionProfile{};
  publish_profile();
}

RouteLights EcuApp::judged_lights() const {
  RouteLights judged;
  for (const gw::model::SignalTiming& light : cal_.lights) (void)judged.push_back(shrink_green(light, cal_.green_margin_s));
  return judged;
}

bool EcuApp::predict_and_decide(const MotionProfile& predecessor, int work_units) {
  if (!predicting_) {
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
    s.lights = &cal_.lights;
    predictor_.begin(s, predecessor, own_);
    predicting_ = true;
  }
  if (!predictor_.advance(work_units * kPredictionPeriodsPerUnit)) return false;
  predicting_ = false;
  prediction_ = predictor_.result();
  decision_ = decide_role(prediction_, judged_lights(), cal_.condition2_min_avg_motor_eff);
  return true;
}

void EcuApp::begin_new_leader(const MotionProfile& predecessor) {
  // The new leader's plan must keep it behind the vehicle ahead (paper eq. 6, t ≥ t_min,k).
  // The bound is placed at the stop lines, where it decides which green the plan can reach;
  // between them the control task's spacing limit keeps the gap. The planner prices a
  // bound at a light's point as part of that light's arrival constraint; a bound at every
  // metre would only be checked on the DP's labels (price_search.hpp).
  fill_min_arrival_times(predecessor, cal_.predecessor_length_m, cal_.cacc.standstill_m, cal_.cacc.headway_s,
                         cal_.s0_m, cal_.ds_m, kMaxSteps + 1, t_min_.data());
  light_t_min_.clear();
  for (const gw::model::SignalTiming& light : cal_.lights) {
    const int k = light_point_index(light.position_m, cal_.s0_m, cal_.ds_m);
    (void)light_t_min_.push_back(k >= 1 && k <= kMaxSteps ? t_min_[static_cast<unsigned>(k)] : -1e300);
  }
  window_lag_ = {};
  start_dp(cal_.s0_m, 0.0, 0.0);
}

PlanPhase EcuApp::plan_step(const MotionProfile* predecessor, int work_units) {
  if (phase_ == PlanPhase::waiting_for_predecessor) {
    if (predecessor == nullptr) return phase_;
    if (!predict_and_decide(*predecessor, work_units)) return phase_;
    if (cal_.leader_plan == LeaderPlan::platoon && platoon_.have_pending) {
      // A platoon round: report, pass on, and let the round's leader decide the role.
      member_after_prediction();
      return phase_;
    }
    if (!decision_.leader) {
      publish_profile();
      return phase_;
    }
    begin_new_leader(*predecessor);
    return phase_;
  }
  if (phase_ == PlanPhase::planning) {
    if (planner_.advance(work_units) == SolveState::done) {
      const PlanResult& r = planner_.result();
      if (platoon_.leading && !platoon_.committed && platoon_.round.round > 0 && r.status != PlanStatus::optimal) {
        // No all-green plan for the tightened windows: the rule goes back to the paper plan.
        finish_round(false);
        return phase_;
      }
      if (cal_.node_index > 1 && r.status != PlanStatus::optimal && !midrun_plan_) {
        // A would-be new leader whose own DP reaches no feasible all-green plan behind its
        // predecessor cannot do better than following: it stays a follower, on the profile it
        // predicted (still in own_), and reports why.
        leader_plan_rejected_ = r.status;
        decision_.leader = false;
        publish_profile();
        if (cal_.leader_plan == LeaderPlan::platoon && platoon_.split_by_leader > 0 &&
            cal_.node_index < cal_.platoon_size) {
          // It stays in the platoon ahead: its successor's prediction of the committed round
          // already follows it, so the commit goes on with it as the tail.
          platoon_.commit = RoundHeader{platoon_.current.leader_node, platoon_.current.round, cal_.node_index, true};
          platoon_.commit_to_forward = true;
        }
      } else if (r.status == PlanStatus::invalid_problem || r.point_count < 2) {
        phase_ = PlanPhase::failed;
      } else {
        profile_from_plan(r, own_);
        publish_profile();
        if (leads_rounds() && !midrun_plan_ && !platoon_.committed) leader_after_plan();
      }
    }
  }
  return phase_;
}

TrackerReference EcuApp::reference_at(double position_m) const {
  TrackerReference ref;
  if (active_ == nullptr || active_->count() < 2) return ref;
  const int last = active_->count() - 1;
  const double end_m = active_->s0_m() + active_->ds_m() * last;
  if (position_m >= end_m) {
    // Past the plan's end: keep its final speed, on schedule at that speed.
    const double v = active_->v_at(last);
    return {v, active_->t_at(last) + (position_m - end_m) / (v > 0.1 ? v : 0.1), 0.0};
  }
  const Reference r = active_->reference_at(position_m);
  ref.speed_mps = r.v_mps;
  ref.time_s = r.t_s;
  ref.accel_mps2 = r.a_mps2;
  return ref;
}

ControlOutputs EcuApp::control_step(const ControlInputs& in_raw) {
  bool radar_lost = false;
  const ControlInputs in = with_radar_hold(in_raw, radar_lost);
  RadarPartnerInputs pi;
  pi.now_s = in.now_s;
  pi.own_position_m = in.position_m;
  pi.radar_valid = in.radar_valid;
  pi.radar_gap_m = in.gap_m;
  pi.beacon_valid = in.beacon_received && in.pred_position_valid && in.beacon_age_s <= cal_.cacc.beacon_timeout_s;
  pi.beacon_age_s = in.beacon_age_s;
  pi.pred_position_m = in.pred_position_m;
  pi.pred_speed_mps = in.pred_speed_mps;
  pi.pred_length_m = cal_.predecessor_length_m;
  (void)partner_.update(pi);
  ControlOutputs out = control_core(in, radar_lost);
  stop_guard_acted_ = false;
  if (active_ != nullptr || recovering_) {
    spat_guard(in, out);
    gap_guard(in, out);
  }
  if (!stop_guard_acted_) retry_fallback_plan(in);
  return out;
}

ControlInputs EcuApp::with_radar_hold(const ControlInputs& in_raw, bool& radar_lost) {
  ControlInputs in = in_raw;
  // Radar hold (kRadarHoldS): a vehicle with a predecessor always has a target, so a missing
  // reading is a sensor dropout, not free road.
  radar_lost = false;
  if (in.radar_valid) {
    if (radar_was_lost_) {
      cacc_.reset(in.accel_mps2);  // in ACC headway first, from the plant's a
      ahead_accel_.reset();
    }
    ahead_accel_.update(in.now_s, in.gap_rate_mps, in.accel_mps2, kAheadAccelFilterS);
    radar_was_lost_ = false;
    radar_seen_ = true;
    radar_gap_m_ = in.gap_m;
    radar_rate_mps_ = in.gap_rate_mps;
    radar_t_s_ = in.now_s;
  } else if (cal_.node_index > 1) {
    const double dt = in.now_s - radar_t_s_;
    if (radar_seen_ && dt <= kRadarHoldS) {
      in.radar_valid = true;
      in.gap_m = radar_gap_m_ + radar_rate_mps_ * dt;
      in.gap_rate_mps = radar_rate_mps_;
    } else {
      radar_lost = true;
      radar_was_lost_ = true;
      radar_lost_since_plan_ = true;
    }
  }
  return in;
}

ControlOutputs EcuApp::control_core(const ControlInputs& in, bool radar_lost) {
  ControlOutputs out;
  leader_ref_valid_ = false;
  // The CACC runs in every mode so that its filter state is always current: a leader's safety
  // limit and a hand-over to following are then bumpless.
  CaccInputs ci;
  ci.gap_m = in.radar_valid ? in.gap_m : 1e6;
  ci.gap_rate_mps = in.radar_valid ? in.gap_rate_mps : 0.0;
  ci.speed_mps = in.speed_mps;
  ci.accel_mps2 = in.accel_mps2;
  // Behind another vehicle than the beacon's sender the beacon is not the target's: ACC.
  ci.beacon_received = in.beacon_received && !partner_.foreign();
  ci.beacon_age_s = in.beacon_age_s;
  ci.pred_command_mps2 = in.pred_command_mps2;
  ci.pred_accel_mps2 = in.pred_accel_mps2;
  const CaccOutput c = cacc_.step(ci);
  out.cacc_mode = c.mode;
  if (active_ == nullptr && recovering_) {
    // Restarted initial leader, re-planning: a gentle stop until the plan is ready.
    out.mode = DriveMode::leader;
    out.command_mps2 = in.speed_mps > 0.0 ? kRecoveryDecelMps2 : 0.0;
    out.target_speed_mps = 0.0;
    return out;
  }
  if (active_ == nullptr) {
    // No profile yet (not released): hold at standstill.
    out.command_mps2 = cal_.vehicle.accel_min_mps2;
    out.target_speed_mps = 0.0;
    cacc_.reset(0.0, true);
    return out;
  }
  if (drive_mode() == DriveMode::follower) {
    out.mode = DriveMode::follower;
    out.command_mps2 = c.command_mps2;
    if (radar_lost) {
      // No gap to follow: slow down, at least as hard as the predecessor says it brakes.
      double u = in.speed_mps > 0.0 ? kRadarLostDecelMps2 : 0.0;
      if (in.beacon_received && in.beacon_age_s <= cal_.cacc.beacon_timeout_s && in.pred_command_mps2 < u)
        u = in.pred_command_mps2;
      out.command_mps2 = u;
      out.safety_override = true;
    }
    out.target_speed_mps = in.speed_mps + c.command_mps2 * cal_.cacc.period_s;
    return out;
  }
  out.mode = DriveMode::leader;
  const TrackerReference ref = reference_at(in.position_m);
  leader_ref_ = ref;
  leader_ref_valid_ = true;
  if (phase_ == PlanPhase::ready && radar_lost_since_plan_ && !radar_lost && in.now_s - ref.time_s > kReplanLagS &&
      in.position_m < cal_.route_length_m) {
    // Far behind schedule: a new plan from here (the old one is tracked until it is ready).
    // Not while the radar is lost: the leader is held below its plan on purpose then.
    if (lag_replans_ < UINT32_MAX) ++lag_replans_;
    midrun_plan_ = true;
    radar_lost_since_plan_ = false;
    start_dp(in.position_m, in.speed_mps, in.now_s);
  }
  const TrackerOutput t = tracker_.step(ref, in.speed_mps, in.now_s);
  out.command_mps2 = t.command_mps2;
  out.target_speed_mps = ref.speed_mps;
  // Spacing limit: a leader keeps its plan unless, one headway ahead, it would come within
  // kLeaderSpacingMarginM of the spacing the policy requires (e + ė·h < margin, eq. 7, with
  // ė = ḋ − h·a as the CACC computes it); then the CACC's (lower) command takes over. The
  // margin makes a queued new leader wait for the vehicle ahead to move off instead of
  // creeping into the standstill distance r.
  const double e_ahead =
      c.spacing_error_m + (in.gap_rate_mps - c.headway_s * in.accel_mps2) * c.headway_s;
  if (in.radar_valid && e_ahead < kLeaderSpacingMarginM && c.command_mps2 < out.command_mps2) {
    out.command_mps2 = c.command_mps2;
    out.safety_override = true;
  }
  if (radar_lost && out.command_mps2 > kRadarLostDecelMps2 && in.speed_mps > 0.0) {
    // A new leader without its radar cannot keep the spacing limit: it slows down as a
    // follower would, so the vehicle ahead (slowing for the same reason) is not run into.
    out.command_mps2 = kRadarLostDecelMps2;
    out.safety_override = true;
  }
  return out;
}

}  // namespace gw::fw

// The ECU application's run-time guards (firmware/app/ecu_app.hpp, docs/campaigns.md "How the
// firmware copes"): the stop-line guard with Condition 1 at run time, the gap guard, and the
// retry of a stop-safe fallback plan. control_step calls them after the mode's controller;
// they only ever lower its command.
#include "firmware/app/ecu_app.hpp"

#include <cmath>

namespace gw::fw {

void EcuApp::retry_fallback_plan(const ControlInputs& in) {
  // A leader standing on a stop-safe fallback (no all-green plan from where its re-plan
  // began), or on a failed re-plan, that the stop-line guard no longer holds: plan again from
  // here (kReplanRetryS).
  if (drive_mode() != DriveMode::leader || !midrun_plan_ || active_ == nullptr) return;
  const bool fallback =
      phase_ == PlanPhase::failed || (phase_ == PlanPhase::ready && planner_.result().status != PlanStatus::optimal);
  if (!fallback || in.speed_mps >= kReplanRetrySpeedMps || in.now_s - dp_started_s_ < kReplanRetryS ||
      in.position_m >= cal_.route_length_m)
    return;
  if (lag_replans_ < UINT32_MAX) ++lag_replans_;
  start_dp(in.position_m, in.speed_mps, in.now_s);
}

void EcuApp::gap_guard(const ControlInputs& in, ControlOutputs& out) {
  if (!in.radar_valid) return;
  GapGuardInputs g;
  g.gap_m = in.gap_m;
  g.gap_rate_mps = in.gap_rate_mps;
  g.speed_mps = in.speed_mps;
  double a = ahead_accel_.accel();
  if (in.beacon_received && in.beacon_age_s <= cal_.cacc.beacon_timeout_s) {
    if (in.pred_accel_mps2 < a) a = in.pred_accel_mps2;
    if (in.pred_command_mps2 < a) a = in.pred_command_mps2;
  }
  g.ahead_decel_mps2 = a < 0.0 ? -a : 0.0;
  g.floor_m = kGapGuardFloorM;
  g.lag_s = cal_.vehicle.driveline_lag_s + cal_.cacc.period_s;
  const double limit = -cal_.vehicle.accel_min_mps2;
  const double b = gap_guard_decel(g, limit > 0.0 ? limit : 1.0);
  if (b < kGapGuardEngageMps2 || -b >= out.command_mps2) return;
  out.command_mps2 = -b;
  out.safety_override = true;
  if (gap_guard_ticks_ < UINT32_MAX) ++gap_guard_ticks_;
}

// Time from standstill-or-v to cover d at constant acceleration a > 0 (d = v·t + a·t²/2).
static double time_to_cover(double d, double v, double a) { return (-v + std::sqrt(v * v + 2.0 * a * d)) / a; }

// Time to cover d with the current speed held (a crawl counts as 0.5 m/s).
static double time_at_speed(double d, double v) { return d / (v > 0.5 ? v : 0.5); }

// time_to_cover, with the speed capped at v_max once reached (v_max ≤ 0: no cap).
static double time_to_cover_capped(double d, double v, double a, double v_max) {
  if (a <= 0.0) return time_at_speed(d, v);
  if (v_max <= 0.0) return time_to_cover(d, v, a);
  if (v >= v_max) return time_at_speed(d, v);
  const double d_up = (v_max * v_max - v * v) / (2.0 * a);
  return d <= d_up ? time_to_cover(d, v, a) : (v_max - v) / a + (d - d_up) / v_max;
}

void EcuApp::spat_guard(const ControlInputs& in, ControlOutputs& out) {
  if (spat_guard_until_plan_ && phase_ == PlanPhase::ready && drive_mode() == DriveMode::leader) {
    spat_guard_until_plan_ = false;
    spat_guarded_ = {};
  }
  const double v = in.speed_mps;
  const double a_max = cal_.vehicle.accel_max_mps2 > 0.0 ? cal_.vehicle.accel_max_mps2 : 1.0;
  for (std::size_t i = 0; i < cal_.lights.size(); ++i) {
    const auto& light = cal_.lights[i];
    const double d = light.position_m - in.position_m;  // front bumper to the stop line
    if (d <= 0.0) {
      spat_guarded_[i] = false;  // passed
      continue;
    }
    const bool near = d <= kSpatGuardHoldM && v <= kSpatGuardHoldSpeedMps;
    bool green_arrival = true;
    if (spat_guarded_[i]) {
      // A changed light: the arrival lies between the earliest (full acceleration) and, near
      // the line, a slow start at kSpatGuardEngageMps2, elsewhere the current speed held; it
      // must be green over all of it, with the green margin left at the end.
      const double t_early = in.now_s + time_to_cover(d, v, a_max);
      const double t_late =
          in.now_s + (near ? time_to_cover(d, v, kSpatGuardEngageMps2) : time_at_speed(d, v));
      green_arrival =
          light.is_green(t_early) && light.time_to_change(t_early) >= (t_late - t_early) + cal_.green_margin_s;
    } else {
      // A light the role and the plan were decided for: the expected arrival must be green,
      // with kStopGuardMarginS of it left. How the arrival is estimated depends on the case.
      auto green_with = [&light](double t, double margin) {
        return light.is_green(t) && light.time_to_change(t) >= margin;
      };
      if (near) {
        // Held at the line: released when even a start at full acceleration, kStopGuardReleaseS
        // early, arrives in green.
        green_arrival = green_with(in.now_s + time_to_cover(d, v, a_max) - kStopGuardReleaseS, kStopGuardMarginS);
      } else if (drive_mode() == DriveMode::leader && active_ != nullptr && !recovering_ && !out.safety_override) {
        // A leader free to follow its plan arrives at the plan's time there plus its lag
        // behind the plan. If that is red it may still catch up: at full acceleration (to the
        // speed limit) after its driveline lag, with the planner's green margin left.
        const double t_here = leader_ref_valid_ ? leader_ref_.time_s : reference_at(in.position_m).time_s;
        const double t_plan = plan_light_t_[i] + (in.now_s - t_here);
        const double lag = cal_.vehicle.driveline_lag_s;
        const double d_after_lag = d - v * lag;
        const double t_hurry =
            in.now_s + lag +
            (d_after_lag > 0.0
                 ? time_to_cover_capped(d_after_lag, v, cal_.vehicle.accel_max_mps2, cal_.speed_limit_mps)
                 : 0.0);
        green_arrival = green_with(t_plan, kStopGuardMarginS) || green_with(t_hurry, cal_.green_margin_s);
      } else {
        // A follower, or a leader held back or without a plan: at its current speed.
        green_arrival = green_with(in.now_s + time_at_speed(d, v), kStopGuardMarginS);
      }
    }
    if (green_arrival) continue;
    double u_stop = 0.0;
    if (near) {
      u_stop = v > 0.0 ? -(v * v) / (2.0 * (d > 0.1 ? d : 0.1)) - kSpatGuardEngageMps2 : -kSpatGuardEngageMps2;
    } else {
      const double a_req = v * v / (2.0 * d);
      if (a_req < kSpatGuardEngageMps2 || a_req > kSpatGuardMaxMps2) continue;
      u_stop = -a_req;
    }
    if (u_stop < out.command_mps2) {
      if (!spat_guarded_[i] && drive_mode() == DriveMode::follower && !recovering_) become_leader_at_light(in, i);
      out.command_mps2 = u_stop;
      out.safety_override = true;
      stop_guard_acted_ = true;
      // The CACC restarts from the applied command: when the light is green again the
      // vehicle moves off from here, not with the command its filter wound up meanwhile.
      cacc_.reset(u_stop);
      if (spat_guard_ticks_ < UINT32_MAX) ++spat_guard_ticks_;
    }
  }
}

void EcuApp::become_leader_at_light(const ControlInputs& in, std::size_t light) {
  // Condition 1 at run time: following would meet the red, so the vehicle leads from here.
  // Its plan passes that light in the next green at the earliest (the one it is being stopped
  // from is lost: a plan that hurried into it would be tracked too late); its predecessor goes
  // on without a bound on it (the gap guard and the spacing limit keep the distance if they
  // meet again).
  decision_.leader = true;
  decision_.reason = RoleReason::condition1;
  const auto& l = cal_.lights[light];
  const double next_green = l.cycle_start(in.now_s) + l.cycle_s();
  light_t_min_.clear();
  for (std::size_t i = 0; i < light; ++i) (void)light_t_min_.push_back(-1e300);
  (void)light_t_min_.push_back(next_green);
  midrun_plan_ = true;
  if (leader_switches_ < UINT32_MAX) ++leader_switches_;
  start_dp(in.position_m, in.speed_mps, in.now_s);
}

}  // namespace gw::fw

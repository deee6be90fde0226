// The ECU application: the Eco-CACC strategy of one vehicle, free of I/O and scheduling.
// The scheduler (or a test) calls
//   - plan_step()    from the planning task and background slices until the role is decided
//                    and the own profile is ready (DP work bounded per call);
//   - control_step() from the 10 ms control task: CACC as a follower, DP-reference tracking
//                    as a leader.
// All memory is inside the object (≈ 740 KB, of which the DP workspace is 522 KB); the host
// keeps one per simulated ECU, the ECU image one static instance.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/app/ecu_calibration.hpp"
#include "firmware/app/platoon_state.hpp"
#include "firmware/control/cacc_controller.hpp"
#include "firmware/control/gap_guard.hpp"
#include "firmware/control/radar_partner.hpp"
#include "firmware/control/trajectory_tracker.hpp"
#include "firmware/model/motor_map.hpp"
#include "firmware/planner/dp_planner.hpp"
#include "firmware/strategy/follower_prediction.hpp"
#include "firmware/strategy/motion_profile.hpp"
#include "firmware/strategy/role_decision.hpp"
#include "firmware/traj_cache/trajectory_cache.hpp"

namespace gw::fw {

// How close (in spacing error, m) a leader may come to its required spacing before the CACC
// limits its command (see control_step).
inline constexpr double kLeaderSpacingMarginM = 0.5;

// A restarted ECU mid-route (docs/campaigns.md "ECU restart"): the initial leader decelerates
// at this rate (a comfortable service brake, named default) while it re-plans from where it is.
inline constexpr double kRecoveryDecelMps2 = -1.0;

// Radar dropout of a vehicle with a predecessor (docs/campaigns.md "Radar"): for up to
// kRadarHoldS after the last valid reading the gap is extrapolated at the last gap rate
// (constant relative speed); after that the gap is unknown and a follower decelerates at
// kRadarLostDecelMps2 (or brakes harder if the predecessor's beacon says it does) until the
// radar is back; a new leader (a leader with a predecessor) caps its tracking command there.
// Named defaults: the paper does not treat sensor faults.
inline constexpr double kRadarHoldS = 0.3;
inline constexpr double kRadarLostDecelMps2 = -1.0;

// A leader that lost its radar since its plan was made and is now more than this far behind
// the plan's schedule (t − t*(s) at its position) re-plans its DP from where it is, as on a
// SPaT change, instead of racing to catch up with a plan whose green windows it can no longer
// make. Named default, 5 s: beyond what the tracker recovers at its schedule gain. (Without a
// radar loss a new leader held back by its spacing limit keeps its plan, as in the paper.)
inline constexpr double kReplanLagS = 5.0;

// A leader whose mid-run re-plan came out as the planner's stop-safe fallback (no all-green
// plan from where it began) or failed, and that now stands (below kReplanRetrySpeedMps) with
// the stop-line guard not holding it, plans again, at most every kReplanRetryS: the fallback
// stops it before a light, and once that light is green a plan from the line reaches it (a
// distance-based DP cannot wait at a standstill, so it is not asked to while it is red).
// Named defaults (ours).
inline constexpr double kReplanRetryS = 2.0;
inline constexpr double kReplanRetrySpeedMps = 0.1;

// Stop-line guard (EcuApp::spat_guard), at every light the vehicle has not passed: Condition 1
// decided each vehicle's place before release, for the fault-free platoon; at run time faults
// stretch the platoon (V2V loss: ACC at the longer headway, lost frames, radar dropouts) and a
// follower's arrival can slip past the green. Each period the vehicle estimates its arrival at
// the stop lines ahead: a leader free to follow its plan at the plan's time there plus its
// current lag behind the plan, or, if that is red, at full acceleration to the speed limit
// after its driveline lag, with the green margin left (it catches up with a lag, where that is
// certain); a vehicle held at the line at full acceleration from there,
// kStopGuardReleaseS early (it never crosses before the green however hard it starts); any
// other vehicle at its current speed. The arrival must be green with kStopGuardMarginS of it
// left. In a fault-free run the guard never acts (paper-I and paper-II are unchanged by it).
// A light whose timing changed at run time (a confirmed SPaT change, update_spat) is checked
// harder, since a follower's place behind its leader, and a leader's plan, were decided for the
// old timing (the initial leader drops this once its re-plan for the new timing is ready):
// the whole arrival window (earliest: full acceleration; latest: its current speed held, or
// near the line a slow start) must be green with the calibration's green margin left.
// Either way, if the arrival is not green and stopping at the stop line needs at least
// kSpatGuardEngageMps2, the vehicle brakes at the rate that stops it there (its command is only
// ever lowered). A follower stopped so at a light it was to pass behind its predecessor
// becomes a leader there (Condition 1 at run time) and plans its DP from where it is, passing
// that light in its next green at the earliest: its platoon goes on without it, and its CACC
// would not close the distance. Stopping harder than kSpatGuardMaxMps2 is the dilemma zone: it
// goes on. Within kSpatGuardHoldM of the line, slow, it holds there until the arrival is green.
// Named defaults: 3.0 m/s² is the deceleration of the ITE yellow-interval formula (10 ft/s²,
// Gazis, Herman & Maradudin 1960); 1 m/s², 2 m and 2 m/s are ours; kStopGuardMarginS = 0: the
// arrival only has to be green.
inline constexpr double kStopGuardMarginS = 0.0;
inline constexpr double kStopGuardReleaseS = 0.2;  // a held vehicle's start, early by this, must be green
inline constexpr double kSpatGuardEngageMps2 = 1.0;
inline constexpr double kSpatGuardMaxMps2 = 3.0;
inline constexpr double kSpatGuardHoldM = 2.0;
inline constexpr double kSpatGuardHoldSpeedMps = 2.0;

// Gap guard (firmware/control/gap_guard.hpp): below every command of a vehicle whose radar
// sees (or holds) a target, the braking that keeps the gap at or above kGapGuardFloorM when
// the vehicle ahead keeps braking as it does. It lowers the command only when that braking is
// at least kGapGuardEngageMps2 (half the usual −4 m/s² command limit: an emergency brake, not
// a comfort one), so a controller that keeps its distance is left alone. It is what stops a
// string safely when its controller does not: the paper's CACC gains correct a spacing error
// very slowly (k_p = 0.001), and a follower in radar-only ACC behind a vehicle braking to a
// stop at a light would otherwise close below r. The braking of the vehicle ahead is its
// beacon's when one is fresh, else (or if harder) the radar's estimate, filtered over
// kAheadAccelFilterS. Named defaults (ours): half the paper's standstill distance r = 2 m,
// 2 m/s², and 0.2 s (the 0.01 m/s range-rate quantum of the DBC, differentiated over 10 ms,
// is a 1 m/s² step; the filter takes it down to 0.05 m/s²).
inline constexpr double kGapGuardFloorM = 1.0;
inline constexpr double kGapGuardEngageMps2 = 2.0;
inline constexpr double kAheadAccelFilterS = 0.2;

// round: the `platoon` leader plan's candidate profile (docs/platoon_leader.md) — published
// and sent on, but the role is not final until the round's leader commits.
enum class PlanPhase : std::uint8_t { waiting_for_predecessor, planning, ready, failed, round };

struct ControlInputs {
  double now_s = 0.0;
  double position_m = 0.0;  // odometer, front bumper, route coordinates
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;
  bool radar_valid = false;  // a predecessor is in range
  double gap_m = 0.0;
  double gap_rate_mps = 0.0;
  bool beacon_received = false;
  double beacon_age_s = 0.0;
  double pred_command_mps2 = 0.0;
  double pred_accel_mps2 = 0.0;
  // The beacon's position (front bumper, when it was sampled) and speed: compared with the
  // radar gap to tell whether the radar sees the beacon's sender (radar_partner.hpp).
  bool pred_position_valid = false;
  double pred_position_m = 0.0;
  double pred_speed_mps = 0.0;
};

struct ControlOutputs {
  double command_mps2 = 0.0;   // to the driveline (speed command frame)
  double target_speed_mps = 0.0;
  DriveMode mode = DriveMode::follower;
  CaccMode cacc_mode = CaccMode::acc;
  bool safety_override = false;  // leader mode limited by the gap to the vehicle ahead
};

class EcuApp {
 public:
  void init(const EcuCalibration& cal);

  // Advances planning by at most `work_units` DP units. `predecessor` is the profile received
  // from the vehicle ahead (nullptr until it has arrived; ignored by the initial leader).
  PlanPhase plan_step(const MotionProfile* predecessor, int work_units);

  ControlOutputs control_step(const ControlInputs& in);

  // The ECU came up (power cycle) while the platoon is already driving: its RAM holds no role
  // and no plan, and the predecessor's table went by before it was there. A vehicle with a
  // predecessor becomes a safe follower at once (CACC, falling back to ACC on radar when no
  // beacon arrives); the initial leader re-plans its DP from its current state (the planner's
  // s0, v0, t0) and decelerates at kRecoveryDecelMps2 until the plan is ready (past the route
  // end it only stops: there is nothing left to plan).
  void resume_in_run(double now_s, double position_m, double speed_mps, double accel_mps2);
  bool recovering() const { return recovering_; }
  // Re-plans started because the leader fell kReplanLagS behind its schedule, or stood on a
  // stop-safe fallback for kReplanRetryS.
  std::uint32_t lag_replans() const { return lag_replans_; }
  // Re-plans started because a confirmed SPaT change altered the lights the plan was made for.
  std::uint32_t spat_replans() const { return spat_replans_; }
  // Control periods in which the stop-line guard lowered the command (kSpatGuard*).
  std::uint32_t spat_guard_ticks() const { return spat_guard_ticks_; }
  // Control periods in which the gap guard lowered the command (kGapGuard*).
  std::uint32_t gap_guard_ticks() const { return gap_guard_ticks_; }
  // Followers that the stop-line guard stopped at a light they were to pass behind their
  // predecessor, and that then became leaders with a plan from there (Condition 1 at run time).
  std::uint32_t leader_switches() const { return leader_switches_; }
  // The radar sees another vehicle than the predecessor whose beacon arrives (a cut-in): the
  // CACC follows it in ACC mode, without the beacon's feed-forward.
  bool radar_target_foreign() const { return partner_.foreign(); }

  // SPaT received at run time. If it differs from the plan's signal timing, the cache slots
  // planned for the old timing are invalidated and a leader re-plans from its current state
  // (it keeps tracking its old reference until the new plan is ready). Returns true on change.
  bool update_spat(const RouteLights& lights, double now_s, double position_m,
                   double speed_mps);

  PlanPhase plan_phase() const { return phase_; }
  DriveMode drive_mode() const { return decision_.leader ? DriveMode::leader : DriveMode::follower; }
  const RoleDecision& decision() const { return decision_; }
  // kNone, or the status of a new leader's DP that was not optimal, so it kept following.
  PlanStatus rejected_leader_plan() const { return leader_plan_rejected_; }
  const Prediction& prediction() const { return prediction_; }
  const MotionProfile& own_profile() const { return own_; }
  const PlanResult& plan() const { return planner_.result(); }
  // The planner behind plan() (its multipliers and light arrivals certify the plan).
  const DpPlanner& planner() const { return planner_; }
  // The last planning problem this ECU started (its t_min points into this EcuApp).
  const PlanningProblem& planning_problem() const { return problem_; }
  std::uint32_t plan_id() const { return plan_id_; }
  const EcuCalibration& calibration() const { return cal_; }
  const TrajectoryCache& cache() const { return cache_; }
  // The table the control task reads (leader) or that goes to the successor (both roles).
  const TrajectoryTable* active_table() const { return active_; }
  const gw::model::MotorMap& motor_map() const { return map_; }

  // ---- platoon-aware leader plan (ecu_app_platoon.cpp, docs/platoon_leader.md) ----------
  // Every published table (own plan or prediction) gets a new number; the node sends each once.
  std::uint32_t table_seq() const { return table_seq_; }
  // The PlatoonRound header that must precede the published table (false: none, paper mode).
  bool round_header(RoundHeader& out) const;
  // A PlatoonRound frame from the predecessor: a candidate announces the next table's round; a
  // commit ends the round (pred: the predecessor's last profile, for a new leader's t_min).
  void on_round_header(const RoundHeader& h, const MotionProfile* pred);
  // The predecessor's table of a later round arrived (the first one goes through plan_step).
  void on_round_table();
  // A follower's report for one light (PlatoonReport frame). Returns false if this ECU does
  // not lead rounds: the node passes the report on to its predecessor.
  bool on_member_report(const MemberReport& part, int light);
  // Own report to send (then cleared by take_report), and a commit to pass on.
  bool take_report(MemberReport& out);
  bool take_commit(RoundHeader& out);
  const PlatoonState& platoon() const { return platoon_; }

 private:
  // The follower prediction runs in DP slices: begun on the first slice with a predecessor,
  // advanced by work_units · kPredictionPeriodsPerUnit periods per slice; then the role.
  bool predict_and_decide(const MotionProfile& predecessor, int work_units);
  void begin_new_leader(const MotionProfile& predecessor);
  void member_after_prediction();
  void leader_after_plan();
  void finish_round(bool plan_ok);
  bool leads_rounds() const {
    return cal_.leader_plan == LeaderPlan::platoon && cal_.node_index < cal_.platoon_size;
  }
  void start_dp(double s0_m, double v0_mps, double t0_s);
  void publish_profile();
  TrackerReference reference_at(double position_m) const;
  // The inputs with a missing radar reading extrapolated for kRadarHoldS; radar_lost: a
  // vehicle with a predecessor has no gap to follow.
  ControlInputs with_radar_hold(const ControlInputs& in, bool& radar_lost);
  ControlOutputs control_core(const ControlInputs& in, bool radar_lost);
  void spat_guard(const ControlInputs& in, ControlOutputs& out);
  void gap_guard(const ControlInputs& in, ControlOutputs& out);
  void become_leader_at_light(const ControlInputs& in, std::size_t light);
  // The lights with their green shrunk by the margin at both ends: what Condition 1 judges.
  RouteLights judged_lights() const;
  void retry_fallback_plan(const ControlInputs& in);
  // The table the control task reads from now on (active_), with its times at the stop lines.
  void set_active(const TrajectoryTable* table);

  EcuCalibration cal_{};
  gw::model::MotorMap map_{};
  CaccController cacc_{CaccParams{}};
  TrajectoryTracker tracker_{TrackerParams{}};
  DpPlanner planner_{};
  PlanningProblem problem_{};
  TrajectoryCache cache_{};
  PlanKey key_{};
  const TrajectoryTable* active_ = nullptr;
  TrajectoryTable predicted_table_{};  // a follower's own predicted profile, for its successor
  // A new leader's earliest arrival at each stop line (behind its predecessor; see
  // min_arrival.hpp), and the per-point bounds of the plan being solved, built from them on
  // that plan's grid.
  LightTimes light_t_min_{};
  std::array<double, kMaxSteps + 1> t_min_{};
  int t_min_count_ = 0;
  MotionProfile own_{};
  Prediction prediction_{};
  FollowerPredictor predictor_{};
  bool predicting_ = false;  // predictor_ holds a prediction in progress
  RoleDecision decision_{};
  PlanPhase phase_ = PlanPhase::waiting_for_predecessor;
  PlatoonState platoon_{};
  std::uint32_t table_seq_ = 0;
  // The leader's green windows lose these lags at their end (platoon rounds; 0 = the paper's).
  std::array<double, kMaxLights> window_lag_{};
  bool bypass_cache_ = false;  // the next start_dp solves even if the cache holds the key
  PlanStatus leader_plan_rejected_ = PlanStatus::none;
  std::uint32_t plan_id_ = 0;
  bool recovering_ = false;  // resume_in_run: no plan from the planning phase
  std::uint32_t lag_replans_ = 0;
  std::uint32_t spat_replans_ = 0;
  std::uint32_t spat_guard_ticks_ = 0;
  std::uint32_t gap_guard_ticks_ = 0;
  std::uint32_t leader_switches_ = 0;
  std::array<bool, kMaxLights> spat_guarded_{};  // lights whose timing changed, ahead of the vehicle
  bool spat_guard_until_plan_ = false;            // initial leader re-planning for a SPaT change
  // The DP running is a re-plan of a driving leader (SPaT change, lag, restart): a plan that
  // is not optimal is then the planner's stop-safe fallback and is tracked, not refused.
  bool midrun_plan_ = false;
  double dp_started_s_ = 0.0;  // t0 of the last DP started
  bool stop_guard_acted_ = false;  // the stop-line guard lowered this period's command
  // The leader's reference at its position this period (control_core), and the active plan's
  // time at each stop line (set_active), for spat_guard.
  TrackerReference leader_ref_{};
  bool leader_ref_valid_ = false;
  std::array<double, kMaxLights> plan_light_t_{};
  // The last valid radar reading (kRadarHoldS extrapolation).
  bool radar_seen_ = false;
  bool radar_was_lost_ = false;  // the CACC restarts bumpless when the radar is back
  bool radar_lost_since_plan_ = false;  // arms the kReplanLagS re-plan
  double radar_gap_m_ = 0.0, radar_rate_mps_ = 0.0, radar_t_s_ = 0.0;
  AheadAccelEstimator ahead_accel_{};  // the vehicle ahead's acceleration from the radar
  // Whether the radar target is the beacon's sender; when it is not, the CACC runs as ACC.
  RadarPartnerCheck partner_{};
};

inline constexpr std::size_t kEcuAppRamBudget = std::size_t{1} * 1024U * 1024U;
static_assert(sizeof(EcuApp) <= kEcuAppRamBudget, "EcuApp exceeds the ECU RAM budget");

}  // namespace gw::fw

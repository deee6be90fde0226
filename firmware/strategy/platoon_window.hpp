// Platoon-aware leader (greenwave's extension of the paper's strategy, docs/platoon_leader.md).
//
// The paper plans a leader for itself; its followers find out (Condition 1) whether they meet
// a red. In the `platoon` leader plan the leader plans for its tail: before release the ECUs
// iterate
//     plan → every follower predicts itself following (predict_following) and reports its
//     predicted light arrivals over the bus → the leader tightens its green windows → replan
// until no follower it keeps reaches a light in red (Condition 1), or keeping them is
// impossible, or costs more than the split. This file holds that rule as pure functions:
//
// Tightening (per light i): with the leader reaching light i at a_L,i and the kept tail T at
// a_T,i, the tail lags by Δ_i = a_T,i − a_L,i. Every vehicle in between passes between the two
// (CACC keeps the order), so all of them pass in the margin-shrunk green [g + m, g + G − m)
// if the leader passes in [g + m, g + G − m − Δ_i): the leader's window loses Δ_i at its end
// (tighten_green). Only lights where a kept follower meets a red are tightened. Δ_i depends on
// the leader's speed there, so the lags only grow from round to round
// (Δ_i ← max(Δ_i + slack, measured + slack), slack = kTailSlackS + kTailSlackPerFollowerS per kept follower): the windows shrink monotonically, and the
// iteration ends (at the latest after kMaxPlatoonRounds).
//
// Split (when the tail cannot fit): the tail becomes the last follower whose measured lag
// leaves the leader at least kMinLeaderWindowS of green at every light. Taking the longest
// prefix that fits for the first sub-platoon, and then the same for the next leader behind
// it, gives every sub-platoon in turn as many vehicles as its green can pass, and the fewest
// sub-platoons (greedy interval cover).
//
// Cost rule (paper eq. (6) weights): J = Σ over the leader and its kept followers of the
// route-dependent eq. (6) cost of each vehicle's profile, α·E + β·Σ M(v_k) + γ·Σ a_k²,
// without the first point's β·M(v_0), which every plan from the same start pays, plus
// μ·P_red for every light a vehicle reaches in red. The kept-together plan is committed only
// if its J does not exceed the J of the paper's plan (round 0) for the same vehicles;
// otherwise the leader goes back to the paper plan and the paper's split.
#pragma once

#include <array>
#include <cstdint>

#include "firmware/model/signal_timing.hpp"
#include "firmware/planner/planner_config.hpp"
#include "firmware/planner/planning_problem.hpp"
#include "firmware/planner/route_lights.hpp"
#include "firmware/strategy/motion_profile.hpp"

namespace gw::fw {

// Followers one leader can account for (the reports it stores per round).
inline constexpr int kMaxPlatoonMembers = 32;
// Rounds (plans) a leader runs before it stops tightening: named default. Each round is one
// pass of the plan down the chain (≈ 270 Hold ticks per hop, docs/platoon_leader.md).
inline constexpr int kMaxPlatoonRounds = 5;
// The shortest green window the leader's DP is given at a light (named default, one
// control-tracking margin): a tail lag that would leave less splits the platoon.
inline constexpr double kMinLeaderWindowS = 1.0;
// Added to a measured tail lag when a light is tightened: the DP plans to the window's edge,
// and a tail predicted exactly at the end of the green is already in the red (half-open
// windows). Named default, 0.2 s: 20 control periods.
inline constexpr double kTailSlackS = 0.2;
// Added per kept follower when a light is tightened: the follower prediction takes the V2V
// beacon as fresh every control period, but a beacon at 10 Hz is up to 0.1 s old, so each
// follower in the real run reacts a little later and the lags add up along the platoon
// (paper-I, 19 followers: the tail passed 1.4 s after its prediction). Named default: one
// beacon period, 0.1 s, per follower.
inline constexpr double kTailSlackPerFollowerS = 0.1;

enum class LeaderPlan : std::uint8_t { paper = 0, platoon = 1 };

// What one follower reports to its leader after predicting itself following (over the bus:
// PlatoonReport frames, one per light).
struct MemberReport {
  int node = 0;
  int round = 0;
  LightTimes arrival_s{};  // predicted arrival at each light of its route; < 0: not reached
  bool condition1 = false;  // following, it reaches a light in red (the margin-shrunk green)
  bool condition2 = false;  // following, Avg(η_tr) below the threshold: it will lead itself
  bool end = false;         // last vehicle of the chain (platoon end, or a Condition-2 vehicle)
  double cost = 0.0;        // route-dependent eq. (6) cost of its predicted profile
};

// A leader's reports of one round, and a J per reporting member, in node order.
using MemberReports = FixedVector<MemberReport, kMaxPlatoonMembers>;
using MemberCosts = FixedVector<double, kMaxPlatoonMembers>;

// The leader's windows for one round.
struct PlatoonRound {
  int leader_node = 0;
  int round = 0;
  int tail_node = 0;  // last follower the round's windows are tightened for (0: all)
  std::array<double, kMaxLights> lag_s{};
  bool final_round = false;  // committed whatever the reports say (back to the paper plan)
};

enum class RoundAction : std::uint8_t { commit = 0, replan = 1 };
enum class RoundWhy : std::uint8_t {
  all_green = 0,      // no kept follower's Condition 1 fires
  tightened = 1,      // some do: the windows shrink by the tail's lag
  split_window = 2,   // the tail's lag leaves less than kMinLeaderWindowS at a light
  dp_infeasible = 3,  // the leader's DP found no all-green plan for the tightened windows
  cost = 4,           // keeping together costs more (J) than the paper plan's split
  round_limit = 5,    // kMaxPlatoonRounds reached
  final_round = 6,    // the paper plan, committed after one of the three above
};
const char* to_string(RoundWhy w);

struct RoundDecision {
  RoundAction action = RoundAction::commit;
  RoundWhy why = RoundWhy::all_green;
  PlatoonRound next{};  // the round to plan (replan)
  int tail_node = 0;    // the last follower kept (commit); its successor leads
  int limiting_light = -1;  // the light whose green limits the platoon (split), 0-based
  double cost_keep = 0.0;  // J of this round's plan for the kept vehicles
  double cost_paper = 0.0;  // J of round 0 for the same vehicles
};

// What the leader knows when a round's reports are complete.
struct RoundInputs {
  RouteLights judged{};  // the margin-shrunk lights (what C1 judges)
  PlatoonRound round{};
  bool plan_ok = true;  // the leader's DP found an all-green plan for the round's windows
  std::array<double, kMaxLights> leader_arrival_s{};
  double leader_cost = 0.0;
  const MemberReports* members = nullptr;  // in node order from leader_node + 1 to the chain end
  // Round 0 (the paper plan): the leader's cost and each member's J (cost + μ·P_red per red).
  double paper_leader_cost = 0.0;
  const MemberCosts* paper_member_cost = nullptr;  // indexed like members (node − leader − 1)
  double red_penalty = 0.0;
};

// The green window the leader plans for at a light whose kept tail lags by lag_s: the
// margin-shrunk window loses lag_s at its end (same cycle).
gw::model::SignalTiming tighten_green(const gw::model::SignalTiming& judged, double lag_s);

// The leader's window length left at a light for a tail lag (≤ 0: the tail cannot fit).
inline double leader_window_s(const gw::model::SignalTiming& judged, double lag_s) { return judged.green_s - lag_s; }

// Lights a member's report reaches in red (against the margin-shrunk windows).
int red_arrivals(const MemberReport& m, const RouteLights& judged);

// The member's J for the cost rule: its cost plus μ·P_red per light reached in red.
double member_cost_with_red(const MemberReport& m, const RouteLights& judged, double red_penalty);

// The route-dependent eq. (6) cost of a profile: α·energy_wh + β·Σ_{k≥1} M(v_k) + γ·Σ a_k²
// with M(v) = (ds/(v + 0.01) − ds/v_des)² (the planner's step cost, step_cost.hpp).
double route_cost(const MotionProfile& p, const PlanningWeights& w, double energy_wh);

// The rule of this file: what the leader does once a round's reports are in.
RoundDecision decide_platoon_round(const RoundInputs& in);

}  // namespace gw::fw

// The platoon-aware leader's rule (firmware/strategy/platoon_window.hpp) on hand-made rounds:
// window tightening, the largest-prefix split, the eq. (6) cost test and the way back to the
// paper plan; then on a short route with real ECUs (EcuApp, in-process rounds): kept together
// where the green allows it, split where it does not.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "firmware/strategy/platoon_window.hpp"
#include "sim_host/runner/platoon_run.hpp"
#include "sim_host/scenario/scenario_loader.hpp"

using namespace gw::fw;
using gw::model::SignalTiming;

namespace {

// One light at 300 m, green [0, 20), red [20, 60); judged with a 1 s margin: [1, 19).
SignalTiming judged_light() { return gw::model::shrink_green(SignalTiming{300.0, 20.0, 40.0, 0.0}, 1.0); }

MemberReport member(int node, double arrival, bool c1, double cost = 10.0) {
  MemberReport m;
  m.node = node;
  m.arrival_s = {arrival};
  m.condition1 = c1;
  m.cost = cost;
  return m;
}

struct Round {
  MemberReports members{};
  MemberCosts paper_cost{};
  RoundInputs in;
  Round(double leader_arrival, int round) {
    in.judged = {judged_light()};
    in.members = &members;
    in.paper_member_cost = &paper_cost;
    in.round.leader_node = 1;
    in.round.round = round;
    in.leader_arrival_s[0] = leader_arrival;
    in.leader_cost = 5.0;
    in.paper_leader_cost = 5.0;
    in.red_penalty = 1e6;
  }
  void add(const MemberReport& m) {
    ASSERT_TRUE(members.push_back(m));
    ASSERT_TRUE(paper_cost.push_back(m.cost));
  }
};

std::string source(const std::string& rel) {
  const char* dir = std::getenv("GREENWAVE_SOURCE_DIR");
  return std::string(dir != nullptr ? dir : ".") + "/" + rel;
}

}  // namespace

TEST(PlatoonWindow, TightenGreenShortensTheWindowEndOnly) {
  const SignalTiming j = judged_light();
  const SignalTiming t = tighten_green(j, 5.0);
  EXPECT_DOUBLE_EQ(t.cycle_s(), j.cycle_s());
  EXPECT_TRUE(t.is_green(1.0));      // the window still opens at g + margin
  EXPECT_TRUE(t.is_green(13.99));
  EXPECT_FALSE(t.is_green(14.0));    // ... and closes lag earlier: 19 − 5
  EXPECT_TRUE(t.is_green(61.0));     // the same in the next cycle
  EXPECT_DOUBLE_EQ(leader_window_s(j, 5.0), 13.0);
  EXPECT_DOUBLE_EQ(tighten_green(j, -3.0).green_s, j.green_s);  // no negative lag
}

TEST(PlatoonWindow, AllGreenCommitsTheWholeChain) {
  Round r(5.0, 0);
  r.add(member(2, 6.2, false));
  r.add(member(3, 7.4, false));
  const RoundDecision d = decide_platoon_round(r.in);
  EXPECT_EQ(d.action, RoundAction::commit);
  EXPECT_EQ(d.why, RoundWhy::all_green);
  EXPECT_EQ(d.tail_node, 3);
}

TEST(PlatoonWindow, TailInRedTightensByItsLagPlusSlack) {
  // Leader at 15 s, followers 1.5 s apart: vehicles 4 and 5 reach the judged light after 19 s.
  Round r(15.0, 0);
  for (int k = 2; k <= 5; ++k) r.add(member(k, 15.0 + 1.5 * (k - 1), 15.0 + 1.5 * (k - 1) >= 19.0));
  const RoundDecision d = decide_platoon_round(r.in);
  ASSERT_EQ(d.action, RoundAction::replan);
  EXPECT_EQ(d.why, RoundWhy::tightened);
  EXPECT_EQ(d.next.round, 1);
  EXPECT_EQ(d.next.tail_node, 5);
  // The tail lags 6 s; slack 0.2 s + 0.1 s for each of the 4 kept followers.
  EXPECT_NEAR(d.next.lag_s[0], 6.0 + kTailSlackS + 4 * kTailSlackPerFollowerS, 1e-12);
  // The leader's new window [1, 19 − 6.6) holds the tail's 6 s lag with the slack.
  EXPECT_FALSE(tighten_green(judged_light(), d.next.lag_s[0]).is_green(19.0 - 6.0));
}

TEST(PlatoonWindow, LagsOnlyGrowFromRoundToRound) {
  Round r(10.0, 1);
  r.in.round.lag_s[0] = 9.0;
  r.add(member(2, 11.5, false));
  r.add(member(3, 19.2, true));  // lag 9.2 < 9.0 + slack? it grew: measured wins
  RoundDecision d = decide_platoon_round(r.in);
  ASSERT_EQ(d.action, RoundAction::replan);
  EXPECT_NEAR(d.next.lag_s[0], 9.2 + kTailSlackS + 2 * kTailSlackPerFollowerS, 1e-12);
  r.in.round.lag_s[0] = 12.0;  // a measured lag below the current one adds the slack only
  d = decide_platoon_round(r.in);
  ASSERT_EQ(d.action, RoundAction::replan);
  EXPECT_NEAR(d.next.lag_s[0], 12.0 + kTailSlackS, 1e-12);
}

TEST(PlatoonWindow, InfeasibleTailSplitsAtTheLargestPrefixThatFits) {
  // The judged window is 18 s long; followers 3 s apart: a tail lag of 3·(k−1) plus slack must
  // leave ≥ kMinLeaderWindowS. Vehicle 6 (lag 15 + 0.2 + 0.5) leaves 2.3 s, vehicle 7 (18 +
  // 0.2 + 0.6) none: the platoon is 1–6, vehicle 7 leads the rest.
  Round r(18.0, 0);
  for (int k = 2; k <= 8; ++k) r.add(member(k, 18.0 + 3.0 * (k - 1), true));
  const RoundDecision d = decide_platoon_round(r.in);
  ASSERT_EQ(d.action, RoundAction::replan);
  EXPECT_EQ(d.why, RoundWhy::split_window);
  EXPECT_EQ(d.limiting_light, 0);
  EXPECT_EQ(d.next.tail_node, 6);
  EXPECT_NEAR(d.next.lag_s[0], 15.0 + kTailSlackS + 5 * kTailSlackPerFollowerS, 1e-12);
  EXPECT_GE(leader_window_s(judged_light(), d.next.lag_s[0]), kMinLeaderWindowS);
}

TEST(PlatoonWindow, SplitRoundCommitsTheKeptPrefix) {
  // The round after the split: the kept 1–6 pass, 7 and 8 (not kept) meet the red.
  Round r(3.0, 1);
  r.in.round.tail_node = 6;
  r.in.round.lag_s[0] = 15.7;
  for (int k = 2; k <= 8; ++k) r.add(member(k, 3.0 + 3.0 * (k - 1), 3.0 + 3.0 * (k - 1) >= 19.0));
  const RoundDecision d = decide_platoon_round(r.in);
  EXPECT_EQ(d.action, RoundAction::commit);
  EXPECT_EQ(d.tail_node, 6);
}

TEST(PlatoonWindow, NoFollowerFitsGoesBackToThePaperPlan) {
  Round r(18.5, 0);
  r.add(member(2, 38.0, true));
  const RoundDecision d = decide_platoon_round(r.in);
  ASSERT_EQ(d.action, RoundAction::replan);
  EXPECT_TRUE(d.next.final_round);
  EXPECT_DOUBLE_EQ(d.next.lag_s[0], 0.0);
}

TEST(PlatoonWindow, ConditionTwoEndsThePlatoon) {
  Round r(15.0, 0);
  r.add(member(2, 16.2, false));
  MemberReport hc = member(3, 17.6, false);
  hc.condition2 = true;
  r.add(hc);
  r.add(member(4, 30.0, true));  // behind the heavy vehicle: its own leader's business
  const RoundDecision d = decide_platoon_round(r.in);
  EXPECT_EQ(d.action, RoundAction::commit);
  EXPECT_EQ(d.tail_node, 2);
}

TEST(PlatoonWindow, KeepingTogetherThatCostsMoreGoesBackToThePaperPlan) {
  Round r(5.0, 1);
  r.in.round.lag_s[0] = 3.0;
  r.add(member(2, 6.0, false, 10.0));
  r.paper_cost[0] = 8.0;  // the paper plan's J for vehicle 2 (already with P_red)
  RoundDecision d = decide_platoon_round(r.in);
  ASSERT_EQ(d.action, RoundAction::replan);
  EXPECT_EQ(d.why, RoundWhy::cost);
  EXPECT_TRUE(d.next.final_round);
  EXPECT_DOUBLE_EQ(d.cost_keep, 15.0);
  EXPECT_DOUBLE_EQ(d.cost_paper, 13.0);
  r.paper_cost[0] = 10.0 + 1e6;  // the paper plan reaches a red: P_red makes it the dearer one
  d = decide_platoon_round(r.in);
  EXPECT_EQ(d.action, RoundAction::commit);
}

TEST(PlatoonWindow, DpFailureAndRoundLimitGoBackToThePaperPlan) {
  Round r(15.0, 2);
  r.add(member(2, 20.0, true));
  r.in.plan_ok = false;
  EXPECT_EQ(decide_platoon_round(r.in).why, RoundWhy::dp_infeasible);
  r.in.plan_ok = true;
  r.in.round.round = kMaxPlatoonRounds - 1;
  const RoundDecision d = decide_platoon_round(r.in);
  EXPECT_EQ(d.why, RoundWhy::round_limit);
  EXPECT_TRUE(d.next.final_round);
}

TEST(PlatoonWindow, FinalRoundCommitsThePaperSplit) {
  Round r(15.0, 3);
  r.in.round.final_round = true;
  r.add(member(2, 16.5, false));
  r.add(member(3, 19.5, true));
  r.add(member(4, 21.0, true));
  const RoundDecision d = decide_platoon_round(r.in);
  EXPECT_EQ(d.action, RoundAction::commit);
  EXPECT_EQ(d.why, RoundWhy::final_round);
  EXPECT_EQ(d.tail_node, 2);  // the paper's Condition 1: vehicle 3 leads
}

TEST(PlatoonWindow, RouteCostLeavesOutTheFirstPointsMobility) {
  MotionProfile p;
  p.point_count = 3;
  p.ds_m = 1.0;
  p.v_mps = {0.0, 9.99, 9.99};
  p.a_mps2 = {0.5, 0.0, 0.0};
  PlanningWeights w{2.0, 10.0, 4.0, 1e6, 10.0};
  // α·E + β·M(v_1) + γ·(a_0² + a_1²) = 2·3 + 10·(1/10 − 1/10)² + 4·0.25 = 7.
  EXPECT_NEAR(route_cost(p, w, 3.0), 7.0, 1e-12);
}

// ---- short route, real ECUs (EcuApp) and plant, in process ---------------------------------

TEST(PlatoonLeaderShortRoute, PaperPlanSplitsPlatoonPlanKeepsAllSixInGreen) {
  gw::sim::Scenario s = gw::sim::load_scenario(source("tests/strategy/platoon_short.toml"));
  ASSERT_TRUE(s.strategy.platoon_leader);
  const gw::sim::RunResult platoon = gw::sim::run_platoon(s);
  s.strategy.platoon_leader = false;
  const gw::sim::RunResult paper = gw::sim::run_platoon(s);
  int paper_leaders = 0;
  for (const auto& v : paper.vehicles) paper_leaders += v.role == gw::fw::DriveMode::leader ? 1 : 0;
  EXPECT_GE(paper_leaders, 2);  // the paper plan splits the platoon (Condition 1)
  double t_paper = 0.0, t_platoon = 0.0;
  for (std::size_t i = 0; i < platoon.vehicles.size(); ++i) {
    const auto& v = platoon.vehicles[i];
    SCOPED_TRACE(v.decision);
    EXPECT_EQ(v.role, i == 0 ? gw::fw::DriveMode::leader : gw::fw::DriveMode::follower);
    EXPECT_TRUE(v.finished);
    EXPECT_EQ(v.red_crossings, 0);
    EXPECT_EQ(v.stops, 0);
    EXPECT_EQ(v.collisions, 0);
    ASSERT_EQ(v.light_arrival_s.size(), 1U);
    EXPECT_TRUE(s.lights[0].is_green(v.light_arrival_s[0]));
    t_platoon += v.travel_time_s;
    t_paper += paper.vehicles[i].travel_time_s;
  }
  EXPECT_LT(t_platoon, t_paper);  // nobody waits a cycle
  EXPECT_NE(platoon.vehicles[0].decision.find("keeps vehicles 1-6 together"), std::string::npos)
      << platoon.vehicles[0].decision;
}

TEST(PlatoonLeaderShortRoute, GreenTooShortForAllSplitsIntoTheLargestSubPlatoons) {
  gw::sim::Scenario s = gw::sim::load_scenario(source("tests/strategy/platoon_short.toml"));
  s.lights[0].green_s = 10.0;  // 8 s of judged green: not six vehicles at ≈ 1.9 s apart
  const gw::sim::RunResult r = gw::sim::run_platoon(s);
  ASSERT_EQ(r.vehicles.size(), 6U);
  int first_split = 0;
  for (const auto& v : r.vehicles) {
    SCOPED_TRACE(v.decision);
    EXPECT_EQ(v.red_crossings, 0);
    EXPECT_EQ(v.stops, 0);
    EXPECT_EQ(v.collisions, 0);
    if (v.index > 1 && v.role == gw::fw::DriveMode::leader && first_split == 0) first_split = v.index;
  }
  ASSERT_GT(first_split, 2);
  const auto& lead = r.vehicles[0].decision;
  EXPECT_NE(lead.find("SPLIT"), std::string::npos) << lead;
  EXPECT_NE(lead.find("at light 1"), std::string::npos) << lead;
  EXPECT_NE(lead.find("keeps vehicles 1-" + std::to_string(first_split - 1)), std::string::npos) << lead;
  const auto& next = r.vehicles[static_cast<std::size_t>(first_split - 1)].decision;
  EXPECT_NE(next.find("platoon split"), std::string::npos) << next;
  // Everyone ahead of the split follows the initial leader (one sub-platoon, then the next).
  for (const auto& v : r.vehicles) {
    if (v.index < first_split) {
      EXPECT_EQ(v.role, v.index == 1 ? gw::fw::DriveMode::leader : gw::fw::DriveMode::follower);
    }
  }
}

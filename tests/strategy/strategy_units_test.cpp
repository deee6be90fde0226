// Strategy building blocks: the profile time cursor, the ECU's lag model, the minimum-arrival
// bound for new leaders, the Condition 1 / 2 decision, and the follower prediction in slices.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "firmware/model/motor_map.hpp"
#include "firmware/model/signal_timing.hpp"
#include "firmware/strategy/follower_prediction.hpp"
#include "firmware/strategy/lag_model.hpp"
#include "firmware/strategy/min_arrival.hpp"
#include "firmware/strategy/motion_profile.hpp"
#include "firmware/strategy/role_decision.hpp"
#include "tests/planner/planner_fixtures.hpp"

using namespace gw::fw;

namespace {
// Constant acceleration a from rest over n 1 m steps: v_k = sqrt(2·a·k), t_k = sqrt(2k/a).
void accelerating_profile(MotionProfile& p, double a, int n) {
  p.point_count = n + 1;
  p.s0_m = 0.0;
  p.ds_m = 1.0;
  for (int k = 0; k <= n; ++k) {
    const auto u = static_cast<unsigned>(k);
    p.v_mps[u] = std::sqrt(2.0 * a * k);
    p.t_s[u] = std::sqrt(2.0 * k / a);
    p.a_mps2[u] = k < n ? a : 0.0;
  }
}
}  // namespace

TEST(ProfileTimeCursor, ReproducesConstantAcceleration) {
  MotionProfile p;
  accelerating_profile(p, 2.0, 100);
  ProfileTimeCursor c(p);
  // s(t) = ½·a·t² = t² for a = 2: at t = 3 s, s = 9 m, v = 6 m/s (exact within the step).
  const auto x = c.at(3.0);
  EXPECT_NEAR(x.s_m, 9.0, 1e-9);
  EXPECT_NEAR(x.v_mps, 6.0, 1e-9);
  // After the end (t_100 = 10 s, v = 20 m/s) the final speed is held: t = 11 → s = 120 m.
  const auto y = c.at(11.0);
  EXPECT_NEAR(y.s_m, 120.0, 1e-9);
  EXPECT_NEAR(y.v_mps, 20.0, 1e-9);
}

TEST(ProfileTimeCursor, WaitsAtStartBeforeFirstTime) {
  MotionProfile p;
  accelerating_profile(p, 1.0, 10);
  for (int k = 0; k <= 10; ++k) p.t_s[static_cast<unsigned>(k)] += 5.0;  // departs at t = 5
  ProfileTimeCursor c(p);
  EXPECT_DOUBLE_EQ(c.at(2.0).s_m, 0.0);
  EXPECT_DOUBLE_EQ(c.at(2.0).v_mps, 0.0);
}

TEST(LagModel, MatchesClosedFormStep) {
  // One 10 ms step from (0, 10, 0) with u = 1, τ = 0.1: e = e^{−0.1} = 0.904837.
  // a = 1 − 0.904837 = 0.095163; v = 10 + 0.01 − 0.1·0.095163 = 10.000484;
  // s = 0.1 + 0.00005 − 0.1·(0.01 − 0.1·0.095163) = 0.1000016.
  const LagModel m(0.1, 0.01);
  const auto x = m.step({0.0, 10.0, 0.0}, 1.0);
  EXPECT_NEAR(x.a_mps2, 0.095163, 1e-6);
  EXPECT_NEAR(x.v_mps, 10.000484, 1e-6);
  EXPECT_NEAR(x.s_m, 0.1000016, 1e-7);
}

TEST(LagModel, NeverReverses) {
  const LagModel m(0.1, 0.01);
  LagState x{0.0, 0.05, -4.0};
  for (int k = 0; k < 100; ++k) x = m.step(x, -4.0);
  EXPECT_DOUBLE_EQ(x.v_mps, 0.0);
  EXPECT_GE(x.a_mps2, 0.0);
}

TEST(MinArrival, KeepsStandstillDistanceAndHeadwayBehindPredecessor) {
  MotionProfile pred;
  accelerating_profile(pred, 2.0, 200);  // front at s = t², from s = 0
  double t_min[50];
  // Follower queued at s0 = −(4.5 + 2) = −6.5 m: at its point k (s = −6.5 + k) it may arrive
  // when the predecessor's front reaches s + 4.5 + 2 = k, i.e. at t = sqrt(k), plus h = 0.7.
  fill_min_arrival_times(pred, 4.5, 2.0, 0.7, -6.5, 1.0, 50, t_min);
  EXPECT_LT(t_min[0], -1e200);  // no bound where it waits at the start
  EXPECT_NEAR(t_min[1], 1.0 + 0.7, 1e-9);
  EXPECT_NEAR(t_min[16], 4.0 + 0.7, 1e-9);
  EXPECT_NEAR(t_min[49], 7.0 + 0.7, 1e-9);
}

namespace {
Prediction following(double a1, double a2, double eff_mech_wh, double eff_batt_wh) {
  Prediction p;
  p.finished = true;
  p.arrival_s = {a1, a2};
  p.energy.traction_wh = eff_batt_wh;
  p.energy.traction_mech_wh = eff_mech_wh;
  return p;
}
const gw::fw::RouteLights kLights = {{600.0, 72.0, 88.0, 0.0}, {2000.0, 75.0, 95.0, 0.0}};
}  // namespace

TEST(RoleDecision, StaysFollowerWhenGreenAndEfficient) {
  const auto d = decide_role(following(60.0, 200.0, 85.0, 100.0), kLights, 0.82);
  EXPECT_FALSE(d.leader);
  EXPECT_EQ(d.reason, RoleReason::none);
  EXPECT_NEAR(d.avg_motor_eff, 0.85, 1e-12);
  EXPECT_TRUE(d.arrival_green[0]);
  EXPECT_TRUE(d.arrival_green[1]);
}

TEST(RoleDecision, ConditionOneOnRedArrivalAtExactSwitch) {
  // 72.0 s is the first instant of red at light 1 ([t_red, t_green)).
  const auto d = decide_role(following(72.0, 200.0, 85.0, 100.0), kLights, 0.82);
  EXPECT_TRUE(d.leader);
  EXPECT_EQ(d.reason, RoleReason::condition1);
  EXPECT_EQ(d.first_red_light, 0);
  EXPECT_FALSE(d.arrival_green[0]);
}

TEST(RoleDecision, ConditionTwoOnLowEfficiency) {
  const auto d = decide_role(following(60.0, 200.0, 79.0, 100.0), kLights, 0.82);
  EXPECT_TRUE(d.leader);
  EXPECT_EQ(d.reason, RoleReason::condition2);
  EXPECT_TRUE(d.condition1_ok);
  EXPECT_FALSE(d.condition2_ok);
}

TEST(RoleDecision, ConditionOneWinsAndUnfinishedPredictionFails) {
  auto p = following(100.0, 200.0, 70.0, 100.0);  // red at light 1 AND inefficient
  EXPECT_EQ(decide_role(p, kLights, 0.82).reason, RoleReason::condition1);
  p = following(60.0, 200.0, 85.0, 100.0);
  p.finished = false;
  EXPECT_EQ(decide_role(p, kLights, 0.82).reason, RoleReason::condition1);
}

TEST(SignalTiming, ShrinkGreenKeepsCycle) {
  const auto s = gw::model::shrink_green(kLights[0], 1.0);
  EXPECT_DOUBLE_EQ(s.cycle_s(), 160.0);
  EXPECT_FALSE(s.is_green(0.5));   // first second of green is excluded
  EXPECT_TRUE(s.is_green(1.0));
  EXPECT_TRUE(s.is_green(70.99));
  EXPECT_FALSE(s.is_green(71.0));  // last second before red is excluded
  EXPECT_TRUE(s.is_green(161.0));
}

// The follower prediction split into slices of a few control periods gives the one-shot
// result bit for bit (same arithmetic, same order), so the ECU can run it in DP slices.
TEST(FollowerPredictor, SlicedEqualsOneShot) {
  gw::model::VehicleParams v = gw::fw::testing::light_vehicle();
  v.driveline_lag_s = 0.1;
  const gw::model::MotorMap& map = gw::fw::testing::light_map();
  MotionProfile lead;
  accelerating_profile(lead, 1.0, 400);  // 0 → 28 m/s over 400 m, then held
  const gw::fw::RouteLights lights = {{250.0, 20.0, 20.0, 0.0}};
  PredictionSetup setup;
  setup.vehicle = &v;
  setup.motor_map = &map;
  setup.predecessor_length_m = 4.5;
  setup.s0_m = -8.0;
  setup.route_end_m = 500.0;
  setup.t_max_s = 200.0;
  setup.lights = &lights;
  auto one = std::make_unique<MotionProfile>();
  const Prediction a = predict_following(setup, lead, *one);
  auto sliced = std::make_unique<MotionProfile>();
  auto predictor = std::make_unique<FollowerPredictor>();
  predictor->begin(setup, lead, *sliced);
  int slices = 1;
  while (!predictor->advance(7)) ++slices;
  const Prediction& b = predictor->result();
  EXPECT_GT(slices, 100);
  ASSERT_TRUE(a.finished);
  EXPECT_EQ(a.finished, b.finished);
  EXPECT_EQ(a.travel_time_s, b.travel_time_s);
  EXPECT_EQ(a.energy.total_wh, b.energy.total_wh);
  EXPECT_EQ(a.energy.avg_motor_eff(), b.energy.avg_motor_eff());
  EXPECT_EQ(a.arrival_s.size(), b.arrival_s.size());
  EXPECT_EQ(a.arrival_s[0], b.arrival_s[0]);
  EXPECT_EQ(a.min_gap_m, b.min_gap_m);
  ASSERT_EQ(one->point_count, sliced->point_count);
  for (int k = 0; k < one->point_count; ++k) {
    const auto u = static_cast<unsigned>(k);
    ASSERT_EQ(one->t_s[u], sliced->t_s[u]) << k;
    ASSERT_EQ(one->v_mps[u], sliced->v_mps[u]) << k;
    ASSERT_EQ(one->a_mps2[u], sliced->a_mps2[u]) << k;
  }
}

// Gap guard (firmware/control/gap_guard.hpp): hand-computed requirements for each case of its
// kinematics, and closed loops on the lag plant of eq. (8) in which a vehicle that otherwise
// keeps its speed is stopped behind a braking vehicle by the guard alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "firmware/control/gap_guard.hpp"
#include "tests/control/lag_plant.hpp"

namespace {

using gw::fw::gap_guard_decel;
using gw::fw::GapGuardInputs;

constexpr double kLimit = 4.0;

GapGuardInputs at(double gap, double v, double vp, double bp, double lag = 0.0) {
  GapGuardInputs in;
  in.gap_m = gap;
  in.speed_mps = v;
  in.gap_rate_mps = vp - v;
  in.ahead_decel_mps2 = bp;
  in.floor_m = 1.0;
  in.lag_s = lag;
  return in;
}

TEST(GapGuard, NothingNeededWhenNotClosingAndAheadNotBraking) {
  EXPECT_EQ(gap_guard_decel(at(12.0, 10.0, 10.0, 0.0), kLimit), 0.0);
  EXPECT_EQ(gap_guard_decel(at(12.0, 10.0, 11.0, 0.0), kLimit), 0.0);
  EXPECT_EQ(gap_guard_decel(at(0.5, 0.0, 0.0, 0.0), kLimit), 0.0);  // standing still
}

TEST(GapGuard, StoppedObstacleNeedsTheStoppingDistance) {
  // v = 10, v_p = 0, g = 26 − 1 = 25: b = v² / (2 g) = 2.0.
  EXPECT_DOUBLE_EQ(gap_guard_decel(at(26.0, 10.0, 0.0, 0.0), kLimit), 2.0);
  // The lag closes w·t_lag first: g = 26 − 1 − 10·0.5 = 20, b = 100 / 40 = 2.5.
  EXPECT_DOUBLE_EQ(gap_guard_decel(at(26.0, 10.0, 0.0, 0.0, 0.5), kLimit), 2.5);
}

TEST(GapGuard, BrakingVehicleAheadBothStopped) {
  // v = v_p = 10, b_p = 2, g = 10: b₁ = 100 / (2·(10 + 25)) = 1/0.7; the speeds never meet.
  EXPECT_NEAR(gap_guard_decel(at(11.0, 10.0, 10.0, 2.0), kLimit), 100.0 / 70.0, 1e-12);
}

TEST(GapGuard, BrakingVehicleAheadSpeedsMeetFirst) {
  // v = 14, v_p = 10, b_p = 1, g = 10: b₁ = 196 / 120 = 1.633; at b₁ the speeds meet after
  // 4 / 0.633 = 6.3 s < t_p = 10 s, so b = b_p + w² / (2 g) = 1 + 16 / 20 = 1.8.
  EXPECT_NEAR(gap_guard_decel(at(11.0, 14.0, 10.0, 1.0), kLimit), 1.8, 1e-12);
  // b_p = 4: t_p = 2.5 s; b₁ = 196 / (2·(10 + 12.5)) = 4.356 > limit: the limit.
  EXPECT_DOUBLE_EQ(gap_guard_decel(at(11.0, 14.0, 10.0, 4.0), kLimit), kLimit);
}

TEST(GapGuard, RadarEstimateOfTheBrakingAhead) {
  // Own a = −1, range rate falling by 0.02 m/s per 10 ms (d(ḋ)/dt = −2): a_p → −3.
  gw::fw::AheadAccelEstimator e;
  EXPECT_EQ(e.accel(), 0.0);
  for (int k = 0; k <= 200; ++k) e.update(k * 0.01, -0.02 * k, -1.0, 0.2);
  EXPECT_NEAR(e.accel(), -3.0, 1e-3);
  e.reset();
  EXPECT_EQ(e.accel(), 0.0);
}

TEST(GapGuard, FloorReachedWhileClosingBrakesAtTheLimit) {
  EXPECT_DOUBLE_EQ(gap_guard_decel(at(0.9, 5.0, 4.0, 0.0), kLimit), kLimit);
  EXPECT_EQ(gap_guard_decel(at(0.9, 5.0, 5.5, 0.0), kLimit), 0.0);  // opening: nothing to do
  // A crawl at the same speed as the vehicle ahead (the radar reads no closing): still brake.
  EXPECT_DOUBLE_EQ(gap_guard_decel(at(0.9, 0.01, 0.01, 0.0), kLimit), kLimit);
  EXPECT_DOUBLE_EQ(gap_guard_decel(at(0.9, 0.01, 0.05, 0.0), kLimit), kLimit);  // opening too slowly
  EXPECT_EQ(gap_guard_decel(at(0.9, 0.01, 0.07, 0.0), kLimit), 0.0);
}

// A vehicle that keeps its speed (command 0) unless the guard asks for more than `engage`,
// 0.7 s + r behind a vehicle that brakes at b_ahead from 15 m/s to a stop. Returns the
// smallest gap.
double closed_loop_min_gap(double b_ahead, bool ahead_decel_known, double engage) {
  gw::test::LagPlant ego;
  ego.v = 15.0;
  double s_ahead = 2.0 + 0.7 * 15.0, v_ahead = 15.0;
  double min_gap = s_ahead - ego.s;
  const double T = 0.01;
  gw::fw::AheadAccelEstimator radar;
  for (int k = 0; k < 3000; ++k) {
    GapGuardInputs in;
    in.gap_m = s_ahead - ego.s;
    // The radar frame's resolution, 0.01 m/s.
    in.gap_rate_mps = std::round((v_ahead - ego.v) * 100.0) / 100.0;
    in.speed_mps = ego.v;
    const double a_est = radar.update(k * T, in.gap_rate_mps, ego.a, 0.2);
    in.ahead_decel_mps2 = ahead_decel_known ? (v_ahead > 0.0 ? b_ahead : 0.0) : std::max(0.0, -a_est);
    in.floor_m = 1.0;
    in.lag_s = ego.tau + T;
    const double b = gap_guard_decel(in, kLimit);
    const double u = b >= engage ? -b : 0.0;
    for (int sub = 0; sub < 10; ++sub) {
      ego.step(u, T / 10.0);
      if (ego.v < 0.0) ego.v = 0.0, ego.a = std::max(ego.a, 0.0);
      const double dv = std::min(v_ahead, b_ahead * T / 10.0);
      s_ahead += (v_ahead - dv / 2.0) * T / 10.0;
      v_ahead -= dv;
      min_gap = std::min(min_gap, s_ahead - ego.s);
    }
  }
  EXPECT_LT(ego.v, 0.05);
  return min_gap;
}

TEST(GapGuard, StopsBehindAHardBrakingVehicleWhoseBrakingItKnows) {
  for (double b : {1.0, 2.0, 3.0}) {
    const double g = closed_loop_min_gap(b, true, 2.0);
    EXPECT_GT(g, 0.8) << "b_ahead " << b;
  }
}

TEST(GapGuard, StopsBehindAHardBrakingVehicleOnRadarAlone) {
  // Without V2V the guard has the braking from the radar's range rate (AheadAccelEstimator),
  // a little later than a beacon would give it.
  for (double b : {1.0, 2.0, 3.0}) {
    const double g = closed_loop_min_gap(b, false, 2.0);
    EXPECT_GT(g, 0.3) << "b_ahead " << b;
  }
}

}  // namespace

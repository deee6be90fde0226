// Leader trajectory tracker: u = a* + k_v·(v* − v) + k_s·v*·(t_now − t*), saturated
// (trajectory_tracker.hpp). Defaults k_v = 1 /s, k_s = 0.25 /s², schedule term ≤ 1 m/s².
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/control/trajectory_tracker.hpp"
#include "tests/control/lag_plant.hpp"

namespace {

using gw::fw::TrackerParams;
using gw::fw::TrackerReference;
using gw::fw::TrajectoryTracker;

TEST(TrajectoryTracker, ConsistentReferenceGivesFeedForwardOnly) {
  const TrajectoryTracker tr(TrackerParams{});
  const auto out = tr.step(TrackerReference{12.0, 40.0, 0.8}, 12.0, 40.0);
  EXPECT_DOUBLE_EQ(out.command_mps2, 0.8);
  EXPECT_DOUBLE_EQ(out.speed_error_mps, 0.0);
  EXPECT_DOUBLE_EQ(out.schedule_error_s, 0.0);
}

TEST(TrajectoryTracker, BehindScheduleAcceleratesMoreAheadLess) {
  const TrajectoryTracker tr(TrackerParams{});
  const TrackerReference ref{10.0, 40.0, 0.5};
  // 0.2 s late at v* = 10 m/s = 2 m behind: +0.25·10·0.2 = +0.5 m/s² → 1.0.
  EXPECT_NEAR(tr.step(ref, 10.0, 40.2).command_mps2, 1.0, 1e-12);
  // 0.2 s early: −0.5 m/s² → 0.0.
  EXPECT_NEAR(tr.step(ref, 10.0, 39.8).command_mps2, 0.0, 1e-12);
  // 1 m/s too slow: +1·1 → 1.5.
  EXPECT_DOUBLE_EQ(tr.step(ref, 9.0, 40.0).command_mps2, 1.5);
  // 10 s late: schedule term limited to +1 m/s² → 1.5.
  EXPECT_DOUBLE_EQ(tr.step(ref, 10.0, 50.0).command_mps2, 1.5);
}

TEST(TrajectoryTracker, SaturatesToVehicleLimits) {
  TrackerParams p{};
  p.accel_max_mps2 = 2.5;  // heavy vehicle
  const TrajectoryTracker tr(p);
  const auto out = tr.step(TrackerReference{15.0, 10.0, 2.4}, 13.0, 10.0);  // 2.4 + 2 = 4.4
  EXPECT_DOUBLE_EQ(out.command_mps2, 2.5);
  EXPECT_TRUE(out.saturated);
}

TEST(TrajectoryTracker, ClosedLoopRemovesAScheduleError) {
  // Reference: constant 10 m/s, t*(s) = s/10. The vehicle starts 1 s late (10 m behind) at
  // the right speed. Linearised: δs̈ + k_v·δṡ + k_s·δs = 0, ζ = 1, ω_n = 0.5 rad/s, so after
  // 20 s the error is ≈ (1 + ω_n t)·e^{−ω_n t} = 11·e^{−10} ≈ 5e-4 of the initial one. The
  // initial demand 0.25·10·1 = 2.5 m/s² is clipped to the 1 m/s² schedule bound, so the real
  // response is slower than the linear one: measured 1.2 cm/s of speed error left at 20 s.
  const TrajectoryTracker tr(TrackerParams{});
  gw::test::LagPlant car{0.0, 10.0, 0.0, 0.1};
  const double t0 = 1.0;  // at s = 0 the plan said t* = 0, we are there at t = 1
  double t = t0;
  for (int k = 0; k < 2000; ++k) {
    const auto out = tr.step(TrackerReference{10.0, car.s / 10.0, 0.0}, car.v, t);
    for (int j = 0; j < 10; ++j) car.step(out.command_mps2, 1e-3);
    t += 0.01;
  }
  const double lateness = t - car.s / 10.0;  // s
  EXPECT_LT(std::abs(lateness), 0.005);        // from 1 s to < 5 ms (driveline lag adds a bit)
  EXPECT_NEAR(car.v, 10.0, 0.02);
}

}  // namespace

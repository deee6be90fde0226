// CACC saturation/anti-windup, V2V degradation (Cacc → CaccHold → Acc → Cacc) and the
// beacon extrapolation, each against hand-computed values (cacc_controller.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "firmware/control/cacc_controller.hpp"
#include "firmware/control/trajectory_tracker.hpp"
#include "tests/control/lag_plant.hpp"

namespace {

using gw::fw::CaccController;
using gw::fw::CaccInputs;
using gw::fw::CaccMode;
using gw::fw::CaccParams;

CaccParams tuned_params() {
  CaccParams p{};
  p.gains = gw::fw::kTunedGains;
  return p;  // h 0.7, r 2, τ 0.1, T 0.01, hold 0.3, timeout 1.0, ACC 1.4 s
}

CaccInputs equilibrium(double v, double h, double r) {
  CaccInputs in{};
  in.gap_m = r + h * v;
  in.speed_mps = v;
  in.beacon_received = true;
  return in;
}

TEST(CaccSaturation, StateIsClampedAndRecoversAtTheFilterRate) {
  CaccParams p = tuned_params();
  p.accel_max_mps2 = 1.5;
  CaccController ctl(p);
  ctl.reset_engaged(0.0);
  // 5 s with a 41 m spacing surplus: w' = k_p·41 = 24.6 m/s² ≫ a_max.
  CaccInputs far = equilibrium(10.0, p.headway_s, p.standstill_m);
  far.gap_m += 41.0;
  for (int i = 0; i < 500; ++i) {
    const auto out = ctl.step(far);
    ASSERT_LE(out.command_mps2, 1.5);  // never beyond the limit
  }
  EXPECT_DOUBLE_EQ(ctl.command(), 1.5);
  EXPECT_TRUE(ctl.step(far).saturated);
  // Back to equilibrium (w' = 0, k_a = 0): u_n = α^n·1.5 with α = e^{−T/h} — the filter
  // leaves the limit on the very first step, no wound-up state to unwind.
  const CaccInputs eq = equilibrium(10.0, p.headway_s, p.standstill_m);
  const double alpha = std::exp(-0.01 / 0.7);  // 0.985816
  auto out = ctl.step(eq);
  EXPECT_NEAR(out.command_mps2, 1.5 * alpha, 1e-12);  // 1.478724
  EXPECT_FALSE(out.saturated);
  for (int i = 1; i < 70; ++i) out = ctl.step(eq);
  EXPECT_NEAR(out.command_mps2, 1.5 * std::exp(-1.0), 1e-9);  // after h = 0.7 s: 0.551819
}

TEST(CaccSaturation, ClosedLoopNeverExceedsLimitsAndCatchesUp) {
  // Leader accelerates at 3 m/s² for 3 s (10 → 19 m/s); follower limited to 1.5 m/s².
  CaccParams p = tuned_params();
  p.accel_max_mps2 = 1.5;
  CaccController ctl(p);
  ctl.reset_engaged(0.0);
  gw::test::LagPlant lead{p.standstill_m + p.headway_s * 10.0, 10.0, 0.0, 0.1};
  gw::test::LagPlant foll{0.0, 10.0, 0.0, 0.1};
  double max_u = -1e9, max_a = -1e9, worst_e = 0.0, e_end = 0.0, min_gap = 1e9;
  for (int k = 0; k < 6000; ++k) {  // 60 s
    const double t = k * 0.01;
    const double u_lead = (t >= 1.0 && t < 4.0) ? 3.0 : 0.0;
    CaccInputs in{lead.s - foll.s, lead.v - foll.v, foll.v, foll.a, true, 0.0, u_lead, lead.a};
    const auto out = ctl.step(in);
    max_u = std::max(max_u, out.command_mps2);
    worst_e = std::max(worst_e, std::abs(out.spacing_error_m));
    e_end = out.spacing_error_m;
    min_gap = std::min(min_gap, in.gap_m);
    for (int j = 0; j < 10; ++j) {
      lead.step(u_lead, 1e-3);
      foll.step(out.command_mps2, 1e-3);
      max_a = std::max(max_a, foll.a);
    }
  }
  std::printf("saturation: worst |e| %.3f m, final e %.4f m, min gap %.3f m\n", worst_e, e_end,
              min_gap);
  EXPECT_LE(max_u, 1.5);
  EXPECT_LE(max_a, 1.5 + 1e-9);  // first-order lag of a bounded command cannot overshoot it
  EXPECT_GT(worst_e, 5.0);       // the limit really bit: the gap opened by several metres
  EXPECT_LT(std::abs(e_end), 0.05);  // and is closed again after 60 s (slowest τ 1.38 s)
  EXPECT_GT(min_gap, p.standstill_m);
}

TEST(CaccModes, AccBeforeTheFirstBeacon) {
  CaccParams p = tuned_params();
  CaccController ctl(p);
  CaccInputs in = equilibrium(0.0, p.headway_s, p.standstill_m);
  in.beacon_received = false;
  in.pred_command_mps2 = 2.0;  // must be ignored
  const auto out = ctl.step(in);
  EXPECT_EQ(out.mode, CaccMode::acc);
  EXPECT_EQ(out.feedforward_weight, 0.0);
  EXPECT_DOUBLE_EQ(out.command_mps2, 0.0);  // e = ė = 0, feed-forward dropped
}

TEST(CaccModes, BeaconExtrapolationFollowsThePredecessorLag) {
  // k_p = k_d = 0, k_a = 1: w' = k_a·(â_{i−1} − a + h·a/τ) + u_{i−1}, a = 0.
  // Beacon u = 2, a = 0, age 0.1 s, τ_{i−1} = 0.1 s: â = 2 + (0 − 2)·e^{−1} = 1.2642411.
  CaccParams p = tuned_params();
  p.gains = {0.0, 0.0, 1.0};
  CaccController ctl(p);
  ctl.reset_engaged(0.0);
  CaccInputs in = equilibrium(10.0, p.headway_s, p.standstill_m);
  in.beacon_age_s = 0.1;
  in.pred_command_mps2 = 2.0;
  in.pred_accel_mps2 = 0.0;
  const double a_hat = 2.0 - 2.0 * std::exp(-1.0);
  const double lambda = (1.0 + 1.0 * 0.7 / 0.1) / 0.7;  // 11.428571 /s
  const double alpha = std::exp(-lambda * 0.01);
  const double beta = (1.0 - alpha) / (lambda * 0.7);
  const auto out = ctl.step(in);
  EXPECT_EQ(out.mode, CaccMode::cacc);
  EXPECT_NEAR(out.command_mps2, beta * (a_hat + 2.0), 1e-12);  // 0.0404745
}

// Leader cruising at 15 m/s then accelerating at 1 m/s² while the beacons stop for 3 s.
struct ModeRun {
  std::vector<CaccMode> sequence;
  std::vector<double> switch_times;
  double max_du = 0.0;
  double max_du_t = 0.0;
  double max_headway = 0.0;
  double min_gap = 1e9;
  double final_headway = 0.0;
  CaccMode final_mode = CaccMode::acc;
};

ModeRun run_outage(double outage_from, double outage_to) {
  const CaccParams p = tuned_params();
  CaccController ctl(p);
  ctl.reset_engaged(0.0);
  gw::test::LagPlant lead{p.standstill_m + p.headway_s * 15.0, 15.0, 0.0, 0.1};
  gw::test::LagPlant foll{0.0, 15.0, 0.0, 0.1};
  double last_beacon_t = 0.0, beacon_u = 0.0, beacon_a = 0.0;
  ModeRun run;
  double prev_u = 0.0;
  for (int k = 0; k <= 2000; ++k) {  // 20 s
    const double t = k * 0.01;
    const double u_lead = (t >= 3.0 && t < 8.0) ? 1.0 : 0.0;
    const bool radio_up = !(t >= outage_from && t < outage_to);
    if (k % 10 == 0 && radio_up) {  // 10 Hz beacons
      last_beacon_t = t;
      beacon_u = u_lead;
      beacon_a = lead.a;
    }
    CaccInputs in{lead.s - foll.s, lead.v - foll.v, foll.v, foll.a, true, t - last_beacon_t,
                  beacon_u, beacon_a};
    const auto out = ctl.step(in);
    if (run.sequence.empty() || run.sequence.back() != out.mode) {
      run.sequence.push_back(out.mode);
      run.switch_times.push_back(t);
    }
    if (std::abs(out.command_mps2 - prev_u) > run.max_du) run.max_du_t = t;
    run.max_du = std::max(run.max_du, std::abs(out.command_mps2 - prev_u));
    run.max_headway = std::max(run.max_headway, out.headway_s);
    run.min_gap = std::min(run.min_gap, in.gap_m);
    run.final_headway = out.headway_s;
    run.final_mode = out.mode;
    prev_u = out.command_mps2;
    for (int j = 0; j < 10; ++j) {
      lead.step(u_lead, 1e-3);
      foll.step(out.command_mps2, 1e-3);
    }
  }
  return run;
}

TEST(CaccModes, StaleBeaconsHoldThenAccThenRecover) {
  // Last beacon before the outage at t = 4.9 s (outage 4.95 … 8.0 s).
  const ModeRun run = run_outage(4.95, 8.0);
  std::printf("outage: max |du| %.5f m/s^2 per step at t = %.2f s, max headway %.4f s, min gap %.3f m\n",
              run.max_du, run.max_du_t, run.max_headway, run.min_gap);
  ASSERT_EQ(run.sequence.size(), 4u);
  EXPECT_EQ(run.sequence[0], CaccMode::cacc);
  EXPECT_EQ(run.sequence[1], CaccMode::cacc_hold);
  EXPECT_EQ(run.sequence[2], CaccMode::acc);
  EXPECT_EQ(run.sequence[3], CaccMode::cacc);
  // age > 0.3 s first at t = 5.21 s; age > 1.0 s first at 5.91 s; fresh beacon at 8.0 s.
  EXPECT_NEAR(run.switch_times[1], 5.21, 1e-9);
  EXPECT_NEAR(run.switch_times[2], 5.91, 1e-9);
  EXPECT_NEAR(run.switch_times[3], 8.00, 1e-9);
  // Headway opened towards 1.4 s at 0.25 s/s during the 2.79 s of CaccHold/Acc:
  // 0.7 + 0.25·2.79 = 1.3975 s, then closed back to h within 20 s.
  EXPECT_NEAR(run.max_headway, 1.3975, 0.003);
  EXPECT_NEAR(run.final_headway, 0.7, 1e-9);
  EXPECT_EQ(run.final_mode, CaccMode::cacc);
  // Bumpless: u is a filter state; the largest step-to-step change over the whole run,
  // transitions included, stays below 0.02 m/s² per 10 ms (jerk ≤ 2 m/s³). Dropping a 1 m/s²
  // feed-forward at once would move u by β·1 = 0.0142 per step; the fade keeps it smaller.
  // Measured: 0.0182 at t = 11.46 s, closing the 14 m of extra gap (0.7 s × 20 m/s) after
  // recovery — the spacing feedback, not a mode switch.
  EXPECT_LT(run.max_du, 0.02);
  EXPECT_GT(run.min_gap, 2.0);
}

}  // namespace

namespace {
TEST(CaccFootprint, SizesWithinBudget) {
  // Reported for the RAM table (docs/spec.md §3.1); the static_asserts in the headers enforce it.
  std::printf("sizeof(CaccController) = %zu B (budget %zu), sizeof(TrajectoryTracker) = %zu B "
              "(budget %zu)\n", sizeof(gw::fw::CaccController), gw::fw::kCaccControllerBudgetBytes,
              sizeof(gw::fw::TrajectoryTracker), gw::fw::kTrajectoryTrackerBudgetBytes);
  EXPECT_LE(sizeof(gw::fw::CaccController), gw::fw::kCaccControllerBudgetBytes);
  EXPECT_LE(sizeof(gw::fw::TrajectoryTracker), gw::fw::kTrajectoryTrackerBudgetBytes);
}
}  // namespace

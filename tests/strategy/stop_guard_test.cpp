// The stop-line guard of the ECU application (firmware/app/ecu_app.hpp, EcuApp::spat_guard)
// on the short route (tests/bus_run/short.toml: one light at 300 m, green [0, 40), red
// [40, 70), green [70, 110), red [110, 140), ...), with the real EcuApps of vehicles 1 and 2
// and a point-mass plant: a follower that falls behind its platoon and would reach the light in
// red stops at the line, becomes a leader there (Condition 1 at run time), plans its DP from
// where it stands and passes in the next green.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

#include "firmware/app/ecu_app.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/scenario/scenario_loader.hpp"

namespace {

using gw::fw::ControlInputs;
using gw::fw::DriveMode;
using gw::fw::EcuApp;
using gw::fw::PlanPhase;

std::string source(const std::string& rel) {
  const char* dir = std::getenv("GREENWAVE_SOURCE_DIR");
  return std::string(dir != nullptr ? dir : ".") + "/" + rel;
}

void plan_to_ready(EcuApp& app, const gw::fw::MotionProfile* predecessor) {
  for (int i = 0; i < 100000 && app.plan_step(predecessor, 1000) != PlanPhase::ready; ++i) {
  }
  ASSERT_EQ(app.plan_phase(), PlanPhase::ready);
}

TEST(StopLineGuard, LateFollowerStopsAtTheLineLeadsFromThereAndPassesInTheNextGreen) {
  const gw::sim::Scenario s = gw::sim::load_scenario(source("tests/bus_run/short.toml"));
  const double light_m = s.lights[0].position_m;
  auto leader = std::make_unique<EcuApp>();
  leader->init(gw::sim::make_ecu_calibration(s, 0));
  plan_to_ready(*leader, nullptr);
  auto app = std::make_unique<EcuApp>();
  app->init(gw::sim::make_ecu_calibration(s, 1));
  plan_to_ready(*app, &leader->own_profile());
  ASSERT_EQ(app->drive_mode(), DriveMode::follower) << "vehicle 2 follows in the fault-free plan";

  // Far behind its platoon at t = 107 s: 30 m before the line at 8 m/s, it would arrive at
  // 110.75 s, in red; stopping there needs 8² / (2·30) = 1.07 m/s². The vehicle ahead is 150 m
  // away at the same speed, its beacon fresh.
  ControlInputs in;
  in.now_s = 107.0;
  in.position_m = light_m - 30.0;
  in.speed_mps = 8.0;
  in.radar_valid = true;
  in.gap_m = 150.0;
  in.beacon_received = true;
  auto out = app->control_step(in);
  EXPECT_NEAR(out.command_mps2, -64.0 / 60.0, 1e-9);
  EXPECT_TRUE(out.safety_override);
  EXPECT_EQ(app->drive_mode(), DriveMode::leader);
  EXPECT_EQ(app->leader_switches(), 1U);
  EXPECT_GE(app->spat_guard_ticks(), 1U);
  EXPECT_EQ(app->plan_phase(), PlanPhase::planning);

  // Closed loop: point mass driven by the command (clamped to the vehicle limits), the DP
  // advanced between periods as the background task would, the vehicle ahead driving on.
  const double dt = 0.01;
  double s_m = in.position_m, v = in.speed_mps, ahead_m = in.position_m + in.gap_m + 4.5, t = in.now_s;
  double crossed_at = -1.0, min_v_before_line = v;
  for (int k = 0; k < 6000 && (crossed_at < 0.0 || t < crossed_at + 3.0); ++k) {
    t += dt;
    if (app->plan_phase() == PlanPhase::planning) app->plan_step(nullptr, 50);
    in.now_s = t;
    in.position_m = s_m;
    in.speed_mps = v;
    in.accel_mps2 = out.command_mps2;
    // The host's radar, as greenwave.dbc carries it: saturated at 250 m.
    in.gap_m = ahead_m - s_m - 4.5 < 250.0 ? ahead_m - s_m - 4.5 : 250.0;
    in.gap_rate_mps = 8.0 - v;
    out = app->control_step(in);
    double a = out.command_mps2;
    a = a < -4.0 ? -4.0 : (a > 4.0 ? 4.0 : a);
    const double v_next = v + a * dt > 0.0 ? v + a * dt : 0.0;
    s_m += 0.5 * (v + v_next) * dt;
    v = v_next;
    ahead_m += 8.0 * dt;
    if (s_m < light_m && v < min_v_before_line) min_v_before_line = v;
    if (s_m >= light_m && crossed_at < 0.0) crossed_at = t;
  }
  EXPECT_EQ(app->plan_phase(), PlanPhase::ready) << "the new leader's DP finished";
  EXPECT_EQ(app->plan().status, gw::fw::PlanStatus::optimal) << "planned again from the line, in the green";
  EXPECT_GT(v, 2.0) << "and drives on";
  EXPECT_LT(min_v_before_line, 0.5) << "it stopped (or nearly) before the line";
  ASSERT_GT(crossed_at, 0.0) << "it never passed the light";
  EXPECT_TRUE(s.lights[0].is_green(crossed_at)) << "crossed at " << crossed_at;
  EXPECT_GE(crossed_at, 140.0);
  EXPECT_LT(crossed_at, 150.0) << "it goes at the start of the next green";
}

}  // namespace

// The paper's two scenarios end to end (in-process, the firmware's EcuApp against the host
// plant): every vehicle passes both lights without stopping and without a red crossing, no
// collision, gaps ≥ r, accelerations within limits; Scenario II trades travel time for energy;
// new leaders arise from Conditions 1 and 2; and the decisions follow their inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "sim_host/runner/platoon_run.hpp"
#include "sim_host/scenario/scenario_loader.hpp"

using namespace gw::sim;

namespace {
// Runs are shared between the tests of this binary (each takes seconds under sanitizers).
const RunResult& run_of(const std::string& name) {
  static std::map<std::string, RunResult> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, run_platoon(load_scenario(name))).first;
  return it->second;
}

void expect_safe_and_green(const std::string& name) {
  const Scenario s = load_scenario(name);
  const RunResult& r = run_of(name);
  ASSERT_EQ(r.vehicles.size(), s.platoon.size());
  for (const auto& v : r.vehicles) {
    SCOPED_TRACE(name + " vehicle " + std::to_string(v.index) + ": " + v.decision);
    const auto& p = s.vehicle(v.index - 1);
    EXPECT_TRUE(v.finished);
    EXPECT_EQ(v.red_crossings, 0);
    EXPECT_EQ(v.stops, 0);
    EXPECT_EQ(v.collisions, 0);
    ASSERT_EQ(v.light_arrival_s.size(), s.lights.size());
    for (std::size_t i = 0; i < s.lights.size(); ++i) EXPECT_TRUE(s.lights[i].is_green(v.light_arrival_s[i]));
    if (v.index > 1) {
      EXPECT_GE(v.min_gap_m, s.cacc.standstill_m - 1e-3);  // r (the queue starts exactly at r)
    }
    EXPECT_LE(v.max_abs_accel_mps2, std::max(p.accel_max_mps2, -p.accel_min_mps2) + 1e-9);
    EXPECT_LE(v.max_speed_kmh, s.route.speed_limit_mps * 3.6 + 0.5);
  }
}
}  // namespace

// One test for both scenarios: CTest runs every TEST in its own process, and a run is the
// expensive part.
TEST(PaperScenarios, BothScenariosEndToEnd) {
  expect_safe_and_green("paper-I");
  expect_safe_and_green("paper-II");
  // Scenario II trades travel time for energy.
  const auto& one = run_of("paper-I");
  const auto& two = run_of("paper-II");
  EXPECT_LT(two.avg_energy_wh(), one.avg_energy_wh());
  EXPECT_GT(two.avg_travel_time_s(), one.avg_travel_time_s());
  // New leaders arise from both conditions.
  for (const char* name : {"paper-I", "paper-II"}) {
    const auto& r = run_of(name);
    int condition1 = 0;
    for (const auto& v : r.vehicles) condition1 += v.reason == gw::fw::RoleReason::condition1;
    EXPECT_GE(condition1, 1) << name;
    const auto& hc = r.vehicles[15];  // the 16th vehicle is the heavy one
    EXPECT_EQ(hc.vehicle_class, "heavy");
    // Scenario II: following, the heavy vehicle's motor runs below the Condition-2 threshold,
    // so it leads. Scenario I: it follows vehicle 1's platoon through light 1 at cruise, where
    // its predicted Avg(eta_tr) (0.85) is above the threshold, so it follows.
    if (std::string(name) == "paper-II") {
      EXPECT_EQ(hc.role, gw::fw::DriveMode::leader) << hc.decision;
      EXPECT_EQ(hc.reason, gw::fw::RoleReason::condition2) << hc.decision;
    }
    EXPECT_EQ(r.vehicles[0].reason, gw::fw::RoleReason::initial);
    // A follower follows its predecessor; a leader follows nobody.
    for (const auto& v : r.vehicles) EXPECT_EQ(v.follows, v.role == gw::fw::DriveMode::leader ? 0 : v.index - 1);
  }
}

// Flipping the inputs flips the decisions: with greens long enough for the whole platoon,
// nobody needs Condition 1; with a threshold below anything a motor reaches, nobody needs
// Condition 2 — and the heavy vehicle follows.
TEST(PaperScenarios, DecisionsFollowTheirInputs) {
  Scenario s = load_scenario("paper-II");
  for (auto& l : s.lights) {
    l.green_s = 900.0;
    l.red_s = 10.0;
  }
  s.strategy.condition2_min_avg_motor_eff = 0.0;
  const RunResult r = run_platoon(s);
  for (const auto& v : r.vehicles) {
    if (v.index == 1) continue;
    EXPECT_EQ(v.role, gw::fw::DriveMode::follower) << v.decision;
  }
  Scenario strict = load_scenario("paper-II");
  strict.strategy.condition2_min_avg_motor_eff = 0.99;  // no motor is that efficient
  const auto plan = plan_platoon(strict);
  // Every follower now fails Condition 2 (or Condition 1 first); each becomes a new leader
  // unless its own DP finds no plan better than following, which its log line then says.
  for (std::size_t i = 1; i < plan.ecus.size(); ++i) {
    const auto& ecu = *plan.ecus[i];
    EXPECT_FALSE(ecu.decision().condition2_ok) << plan.decisions[i];
    EXPECT_NE(ecu.decision().reason, gw::fw::RoleReason::none) << plan.decisions[i];
    EXPECT_TRUE(ecu.decision().leader || ecu.rejected_leader_plan() != gw::fw::PlanStatus::none) << plan.decisions[i];
  }
  int leaders = 0;
  for (const auto& e : plan.ecus) leaders += e->decision().leader;
  EXPECT_GT(leaders, 3);  // the default scenario has 3
}

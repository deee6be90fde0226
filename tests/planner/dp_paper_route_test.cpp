// The planner on the paper route (both scenarios), slicing, heap use, start states, fallback.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <random>

#include "firmware/planner/dp_planner.hpp"
#include "sim_host/planning/planning_problem_builder.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/planner/planner_fixtures.hpp"

// Allocation counter: every operator new in this binary goes through here. GCC (-O1 and up)
// inlines these replacements into gtest's `new TestClass` and then flags the malloc/free pair
// as a mismatched new/delete, though replacing both is exactly what the standard allows.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace {
std::atomic<long> g_allocations{0};
}
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace gw::fw {
namespace {

struct Plan {
  gw::sim::Scenario scenario;
  std::unique_ptr<gw::model::MotorMap> map;
  PlanningProblem problem;
};

Plan paper_problem(const char* name) {
  Plan p{gw::sim::load_scenario(name), nullptr, {}};
  p.map = std::make_unique<gw::model::MotorMap>(p.scenario.vehicle(0).motor);
  p.problem = gw::sim::make_planning_problem(p.scenario, 0, 0.0, 0.0, 0.0, *p.map);
  return p;
}

void expect_respects_limits(const PlanningProblem& p, const PlanResult& r) {
  ASSERT_GT(r.point_count, 1);
  for (int k = 0; k + 1 < r.point_count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_LE(r.v_mps[i + 1], p.speed_limit_at(r.s0_m + (k + 1) * r.ds_m) + 1e-12);
    EXPECT_GE(r.v_mps[i + 1], 0.0);
    EXPECT_LE(r.a_mps2[i], p.a_max_mps2 + 1e-9);
    EXPECT_GE(r.a_mps2[i], p.a_min_mps2 - 1e-9);
    EXPECT_GT(r.t_s[i + 1], r.t_s[i]);
  }
}

TEST(DpPaperRoute, BothScenariosPassBothLightsOnGreenWithinLimits) {
  auto planner = std::make_unique<DpPlanner>();
  for (const char* name : {"paper-I", "paper-II"}) {
    const Plan plan = paper_problem(name);
    const PlanResult& r = planner->solve(plan.problem);
    ASSERT_EQ(r.status, PlanStatus::optimal) << name;
    EXPECT_EQ(r.point_count, 2501) << name;  // 2500 steps of 1 m
    expect_respects_limits(plan.problem, r);
    EXPECT_LE(r.t_s[2500], plan.problem.t_max_s) << name;
    ASSERT_EQ(r.lights.size(), 2u);
    for (int l = 0; l < 2; ++l) {
      const LightPass& pass = r.lights[static_cast<std::size_t>(l)];
      EXPECT_TRUE(pass.green) << name << " light " << l + 1;
      EXPECT_TRUE(plan.problem.lights[static_cast<std::size_t>(l)].is_green(r.t_s[static_cast<std::size_t>(pass.step)]));
    }
    EXPECT_EQ(r.lights[0].step, 600);
    EXPECT_EQ(r.lights[1].step, 2000);
    EXPECT_EQ(r.cost.red_arrivals, 0);
  }
}

TEST(DpPaperRoute, ScenarioTwoTradesTimeForEnergy) {
  auto planner = std::make_unique<DpPlanner>();
  const Plan one = paper_problem("paper-I");
  const Plan two = paper_problem("paper-II");
  const PlanResult r1 = planner->solve(one.problem);
  const PlanResult& r2 = planner->solve(two.problem);
  EXPECT_LT(r2.cost.energy_wh, r1.cost.energy_wh);
  EXPECT_GT(r2.travel_time_s(), r1.travel_time_s());
}

TEST(DpPaperRoute, SlicedSolveEqualsOneShotBitForBit) {
  const Plan plan = paper_problem("paper-II");
  auto one_shot = std::make_unique<DpPlanner>();
  auto sliced = std::make_unique<DpPlanner>();
  const PlanResult& a = one_shot->solve(plan.problem);
  for (const int slice : {1, 7, 20}) {
    sliced->start(plan.problem);
    int calls = 0;
    while (sliced->advance(slice) != SolveState::done) ++calls;
    const PlanResult& b = sliced->result();
    EXPECT_GT(calls, 2500 / slice - 1);
    ASSERT_EQ(b.point_count, a.point_count);
    EXPECT_EQ(std::memcmp(b.v_mps.data(), a.v_mps.data(), sizeof(double) * static_cast<std::size_t>(a.point_count)), 0);
    EXPECT_EQ(std::memcmp(b.t_s.data(), a.t_s.data(), sizeof(double) * static_cast<std::size_t>(a.point_count)), 0);
    EXPECT_EQ(std::memcmp(b.a_mps2.data(), a.a_mps2.data(), sizeof(double) * static_cast<std::size_t>(a.point_count)), 0);
    EXPECT_EQ(std::memcmp(&b.cost, &a.cost, sizeof(PlanCost)), 0);
    EXPECT_EQ(sliced->transitions_evaluated(), one_shot->transitions_evaluated());
  }
}

TEST(DpPaperRoute, SolveMakesNoHeapAllocation) {
  const Plan plan = paper_problem("paper-I");
  auto planner = std::make_unique<DpPlanner>();
  const long before = g_allocations.load();
  planner->start(plan.problem);
  while (planner->advance(50) != SolveState::done) {
  }
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(planner->result().status, PlanStatus::optimal);
  // A short route with a light: the exhaustive short-route search runs as well.
  std::mt19937 rng(5);
  const PlanningProblem tiny = testing::tiny_problem(rng, 6, true);
  const long before_tiny = g_allocations.load();
  planner->start(tiny);
  while (planner->advance(50) != SolveState::done) {
  }
  EXPECT_EQ(g_allocations.load() - before_tiny, 0);
  EXPECT_TRUE(planner->exhaustive());
  // The counter works: a std::vector would be seen.
  const long before_probe = g_allocations.load();
  auto* probe = new int(3);
  EXPECT_EQ(g_allocations.load() - before_probe, 1);
  delete probe;
}

TEST(DpPaperRoute, PlansMidRouteFromAPredictedState) {
  Plan plan = paper_problem("paper-I");
  // A new leader at s = 812.4 m doing 9.73 m/s at t = 90 s (light 2 at 2000 m is green from
  // 170 s to 245 s in its second cycle).
  plan.problem.s0_m = 812.4;
  plan.problem.v0_mps = 9.73;
  plan.problem.t0_s = 90.0;
  auto planner = std::make_unique<DpPlanner>();
  const PlanResult& r = planner->solve(plan.problem);
  ASSERT_EQ(r.status, PlanStatus::optimal);
  EXPECT_EQ(r.point_count, 1689);  // ceil(2500 − 812.4) = 1688 steps
  EXPECT_DOUBLE_EQ(r.v_mps[0], 9.73);
  EXPECT_DOUBLE_EQ(r.t_s[0], 90.0);
  EXPECT_EQ(r.lights[0].step, -1);  // light 1 is behind
  EXPECT_EQ(r.lights[1].step, 1188);  // round(2000 − 812.4)
  EXPECT_TRUE(r.lights[1].green);
  expect_respects_limits(plan.problem, r);
}

TEST(DpPaperRoute, UnreachableEndReturnsStopSafeFallback) {
  Plan plan = paper_problem("paper-I");
  plan.problem.t_max_s = 100.0;  // 2500 m at ≤ 60 km/h needs ≥ 150 s
  auto planner = std::make_unique<DpPlanner>();
  plan.problem.s0_m = 500.0;
  plan.problem.v0_mps = 10.0;
  const PlanResult& r = planner->solve(plan.problem);
  EXPECT_EQ(r.status, PlanStatus::infeasible);
  // Stops one step before light 1 (600 m): a = −10²/(2·99) = −0.50505 m/s², 99 steps.
  ASSERT_GT(r.point_count, 1);
  EXPECT_NEAR(r.a_mps2[0], -100.0 / 198.0, 1e-12);
  EXPECT_EQ(r.v_mps[static_cast<std::size_t>(r.point_count - 1)], 0.0);
  EXPECT_LE(r.s0_m + (r.point_count - 1) * r.ds_m, 599.0 + 1e-9);
}

TEST(DpPaperRoute, RedThatCannotBeAvoidedGivesStopFallback) {
  Plan plan = paper_problem("paper-I");
  // At 590 m doing 2 m/s at t = 71.5 s: light 1 turns red at 72 s, 10 m ahead (≥ 1.3 s away
  // even at a_max), and the next green starts at 160 s; t_max = 150 s forbids waiting.
  plan.problem.s0_m = 590.0;
  plan.problem.v0_mps = 2.0;
  plan.problem.t0_s = 71.5;
  plan.problem.t_max_s = 230.0;
  auto planner = std::make_unique<DpPlanner>();
  const PlanResult& r = planner->solve(plan.problem);
  EXPECT_EQ(r.status, PlanStatus::red_unavoidable);
  EXPECT_EQ(r.v_mps[static_cast<std::size_t>(r.point_count - 1)], 0.0);
  EXPECT_LE(r.s0_m + (r.point_count - 1) * r.ds_m, 599.0 + 1e-9);
}

TEST(DpPaperRoute, RejectsProblemsBeyondCapacity) {
  Plan plan = paper_problem("paper-I");
  auto planner = std::make_unique<DpPlanner>();
  PlanningProblem p = plan.problem;
  p.velocity_step_mps = 0.05;  // 334 speed points > kMaxVelocityPoints
  EXPECT_EQ(planner->solve(p).status, PlanStatus::invalid_problem);
  p = plan.problem;
  p.route_length_m = 5000.0;  // > kMaxSteps
  EXPECT_EQ(planner->solve(p).status, PlanStatus::invalid_problem);
  p = plan.problem;
  p.motor_map = nullptr;
  EXPECT_EQ(planner->solve(p).status, PlanStatus::invalid_problem);
  EXPECT_EQ(planner->result().point_count, 0);
}

}  // namespace
}  // namespace gw::fw

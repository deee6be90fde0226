// Per-point minimum arrival time t_min,k (paper eq. 6) and the accuracy of the time-price
// classes where a red light makes the time label matter.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include "firmware/planner/dp_planner.hpp"
#include "firmware/planner/dual_bound.hpp"
#include "sim_host/planning/planning_problem_builder.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/planner/planner_fixtures.hpp"
#include "tests/planner/reference_dp.hpp"

namespace gw::fw {
namespace {

using testing::light_map;
using testing::light_vehicle;
using testing::tiny_problem;

struct Paper {
  gw::sim::Scenario scenario;
  std::unique_ptr<gw::model::MotorMap> map;
  PlanningProblem problem;
};

Paper paper_one() {
  Paper p{gw::sim::load_scenario("paper-I"), nullptr, {}};
  p.map = std::make_unique<gw::model::MotorMap>(p.scenario.vehicle(0).motor);
  p.problem = gw::sim::make_planning_problem(p.scenario, 0, 0.0, 0.0, 0.0, *p.map);
  return p;
}

// A predecessor cruising at 10 m/s with a 2 s lead: t_min,k = 2 + k·1 m/(10 m/s). It passes
// light 1 (600 m) at 62 s (green until 72 s) and light 2 (2000 m) at 202 s (green 170–245 s),
// so a green plan behind it exists; the free plan (≈ 11 m/s on average) is ahead of it.
TEST(DpTimeLimits, BindingMinimumTimeChangesThePlanAndHoldsAtEveryPoint) {
  const Paper paper = paper_one();
  auto planner = std::make_unique<DpPlanner>();
  const PlanResult free_plan = planner->solve(paper.problem);
  ASSERT_EQ(free_plan.status, PlanStatus::optimal);
  std::vector<double> t_min(2501);
  for (int k = 0; k <= 2500; ++k) t_min[static_cast<std::size_t>(k)] = 2.0 + k * 0.1;
  int ahead = 0;
  for (int k = 1; k <= 2500; ++k) ahead += free_plan.t_s[static_cast<std::size_t>(k)] < t_min[static_cast<std::size_t>(k)];
  ASSERT_GT(ahead, 100);  // the constraint binds for the free plan
  PlanningProblem p = paper.problem;
  p.t_min_s = t_min.data();
  p.t_min_count = 2501;
  planner->start(p);
  t_min.assign(t_min.size(), 1e9);  // read only inside start(): later changes do not matter
  while (planner->advance(kPlannerUnitsPerSlice) != SolveState::done) {
  }
  const PlanResult& r = planner->result();
  ASSERT_EQ(r.status, PlanStatus::optimal);
  ASSERT_EQ(r.point_count, 2501);
  for (int k = 1; k <= 2500; ++k) {
    ASSERT_GE(r.t_s[static_cast<std::size_t>(k)], 2.0 + k * 0.1) << "point " << k;
  }
  EXPECT_GT(r.optimal_cost.total, free_plan.optimal_cost.total);
  EXPECT_GT(r.travel_time_s(), free_plan.travel_time_s());
  EXPECT_TRUE(r.lights[0].green);
  EXPECT_TRUE(r.lights[1].green);
}

// t_min,k = t0 + k·ds/v_top − 1 s can never bind (no path is faster than v_top): bit-identical.
TEST(DpTimeLimits, NonBindingMinimumTimeLeavesThePlanBitIdentical) {
  const Paper paper = paper_one();
  auto planner = std::make_unique<DpPlanner>();
  const PlanResult free_plan = planner->solve(paper.problem);
  const double v_top = 166 * paper.problem.velocity_step_mps;  // floor(16.67/0.1)·0.1
  std::vector<double> t_min(2501);
  for (int k = 0; k <= 2500; ++k) t_min[static_cast<std::size_t>(k)] = k / v_top - 1.0;
  PlanningProblem p = paper.problem;
  p.t_min_s = t_min.data();
  p.t_min_count = 2501;
  const PlanResult& r = planner->solve(p);
  ASSERT_EQ(r.point_count, free_plan.point_count);
  const auto n = sizeof(double) * static_cast<std::size_t>(r.point_count);
  EXPECT_EQ(std::memcmp(r.v_mps.data(), free_plan.v_mps.data(), n), 0);
  EXPECT_EQ(std::memcmp(r.t_s.data(), free_plan.t_s.data(), n), 0);
  EXPECT_EQ(std::memcmp(r.a_mps2.data(), free_plan.a_mps2.data(), n), 0);
  EXPECT_EQ(std::memcmp(&r.cost, &free_plan.cost, sizeof(PlanCost)), 0);
}

// A minimum time at the end beyond t_max leaves no feasible path: the fallback status.
TEST(DpTimeLimits, MinimumTimeBeyondTmaxIsInfeasible) {
  const Paper paper = paper_one();
  std::vector<double> t_min(2501, 0.0);
  t_min[2500] = paper.problem.t_max_s + 1.0;
  PlanningProblem p = paper.problem;
  p.t_min_s = t_min.data();
  p.t_min_count = 2501;
  auto planner = std::make_unique<DpPlanner>();
  EXPECT_EQ(planner->solve(p).status, PlanStatus::infeasible);
  p.t_min_s = nullptr;  // a count without an array is an invalid problem
  EXPECT_EQ(planner->solve(p).status, PlanStatus::invalid_problem);
}

// Tiny instances (7^6 sequences) with t_min,k = (k − 1)·ds/(1.2 m/s) from point 2 on: after the
// first step the average speed must stay ≤ 1.2 m/s (the grid allows 3 m/s). Brute force
// enumerates every sequence (every light in green, as the planner's plans).
TEST(DpTimeLimits, MinimumTimeMatchesBruteForceOnTinyInstances) {
  std::mt19937 rng(77);
  auto planner = std::make_unique<DpPlanner>();
  int binding = 0;
  int exact = 0;
  int feasible = 0;
  for (int trial = 0; trial < 8; ++trial) {
    PlanningProblem p = tiny_problem(rng, 6, trial % 2 == 1);
    const reference::ReferenceResult free_brute = reference::brute_force(p);
    std::vector<double> t_min(7);
    for (int k = 0; k < 7; ++k) t_min[static_cast<std::size_t>(k)] = k < 2 ? 0.0 : (k - 1) * p.ds_m / 1.2;
    p.t_min_s = t_min.data();
    p.t_min_count = 7;
    const reference::ReferenceResult brute = reference::brute_force_green(p);
    if (!brute.feasible) continue;
    ++feasible;
    if (brute.cost > free_brute.cost + 1e-9) ++binding;
    const PlanResult& r = planner->solve(p);
    // A t_min at every point (not only at the lights, where the price search handles it) is
    // checked on the passes' time labels only, an approximation; on a short route the
    // exhaustive search then finds the optimum.
    ASSERT_EQ(r.status, PlanStatus::optimal) << "trial " << trial;
    EXPECT_TRUE(planner->exhaustive()) << "trial " << trial;
    EXPECT_NEAR(r.cost.total, brute.cost, 1e-9 * (1.0 + std::abs(brute.cost))) << "trial " << trial;
    if (std::abs(r.cost.total - brute.cost) <= 1e-9 * (1.0 + std::abs(brute.cost))) ++exact;
    for (int k = 1; k < r.point_count && r.status == PlanStatus::optimal; ++k) {
      EXPECT_GE(r.t_s[static_cast<std::size_t>(k)], t_min[static_cast<std::size_t>(k)]);
    }
  }
  EXPECT_GE(feasible, 6);
  EXPECT_GE(binding, 5);
  EXPECT_EQ(exact, feasible);
}

// A reduced instance where the light binds: 400 m at ds = 1 m from 8 m/s, speeds 0..12 m/s at
// 0.1 m/s, a light at 300 m that is red when the free optimum would pass. The plan's gap to the
// certified lower bound (dual_bound.hpp) stays ≤ 2 % of the route-dependent cost.
TEST(DpTimeLimits, GapToTheBoundIsSmallWhenTheLightBinds) {
  PlanningProblem p;
  p.route_length_m = 400.0;
  p.ds_m = 1.0;
  p.speed_limit_mps = 12.0;
  p.t_max_s = 200.0;
  p.vehicle = light_vehicle();
  p.motor_map = &light_map();
  p.a_min_mps2 = -2.0;
  p.a_max_mps2 = 2.0;
  p.velocity_step_mps = 0.1;
  p.v0_mps = 8.0;
  (void)p.lights.resize(1);
  p.lights[0] = gw::model::SignalTiming{300.0, 20.0, 40.0, 0.0};
  auto planner = std::make_unique<DpPlanner>();
  auto bound = std::make_unique<DualBound>();
  for (const double alpha : {0.0, 2.0}) {
    p.weights = PlanningWeights{alpha, 1.0, 0.1, 1.0e6, 10.0};
    PlanningProblem free = p;
    free.lights.clear();
    const PlanResult free_plan = planner->solve(free);
    ASSERT_FALSE(p.lights[0].is_green(free_plan.t_s[300])) << "the light must bind, alpha " << alpha;
    const PlanResult& r = planner->solve(p);
    ASSERT_EQ(r.status, PlanStatus::optimal) << "alpha " << alpha;
    EXPECT_TRUE(r.lights[0].green);
    const BoundResult& b = bound->compute(p, r.cost.total, nullptr, nullptr);
    EXPECT_LE(b.bound, r.cost.total + 1e-9 * r.cost.total);
    EXPECT_LT(route_dependent_gap(r.cost.total, b.bound, b.fixed_cost), 0.02) << "alpha " << alpha;
    EXPECT_GT(b.bound, free_plan.cost.total + 0.5);  // the light costs something
  }
}

}  // namespace
}  // namespace gw::fw

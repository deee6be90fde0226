// The planner's optimality certificate (firmware/planner/dual_bound.hpp): the bound is below
// every feasible plan, equals brute force where the relaxation is tight, and the paper plans
// meet the gap target on the route-dependent cost.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "firmware/planner/dp_planner.hpp"
#include "firmware/planner/dual_bound.hpp"
#include "firmware/planner/step_cost.hpp"
#include "sim_host/planning/planning_problem_builder.hpp"
#include "sim_host/runner/platoon_run.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/planner/generated_instances.hpp"
#include "tests/planner/planner_fixtures.hpp"
#include "tests/planner/reference_dp.hpp"

namespace gw::fw {
namespace {

using testing::tiny_problem;

double tol(double x) { return 1e-9 * (1.0 + std::abs(x)); }

// Tiny instances (7^6 speed sequences) with and without a light and a binding t_min at the
// light: bound ≤ brute-force optimum over the feasible plans = planner cost.
TEST(DpCertificate, BoundBelowBruteForceBelowPlanOnTinyInstances) {
  std::mt19937 rng(2024);
  auto planner = std::make_unique<DpPlanner>();
  auto bound = std::make_unique<DualBound>();
  int exact = 0;
  int feasible = 0;
  int binding = 0;
  for (int trial = 0; trial < 24; ++trial) {
    PlanningProblem p = tiny_problem(rng, 6, trial % 3 != 0);
    std::array<double, 7> t_min{};
    for (double& t : t_min) t = -1e300;
    if (trial % 3 == 2 && static_cast<int>(p.lights.size()) == 1) {
      const int k = light_point_index(p.lights[0].position_m, p.s0_m, p.ds_m);
      t_min[static_cast<std::size_t>(k)] = k * p.ds_m / 1.5;  // no faster than 1.5 m/s on average to the light
      p.t_min_s = t_min.data();
      p.t_min_count = 7;
    }
    const reference::ReferenceResult brute = reference::brute_force_green(p);
    const PlanResult& r = planner->solve(p);
    EXPECT_TRUE(planner->exhaustive()) << "trial " << trial;  // a 6-step route: searched exhaustively
    const BoundResult& b = bound->compute(p, brute.feasible ? brute.cost : 1e300, nullptr, nullptr);
    ASSERT_TRUE(b.valid);
    if (!brute.feasible) {
      EXPECT_NE(r.status, PlanStatus::optimal) << "trial " << trial;
      continue;
    }
    ++feasible;
    EXPECT_LE(b.bound, brute.cost + tol(brute.cost)) << "trial " << trial;
    if (r.status == PlanStatus::optimal) {
      EXPECT_GE(r.cost.total, brute.cost - tol(brute.cost)) << "trial " << trial;  // never beats the optimum
      if (std::abs(r.cost.total - brute.cost) <= tol(brute.cost)) ++exact;
    }
    PlanningProblem free = p;
    free.lights.clear();
    if (reference::brute_force_green(free).cost < brute.cost - tol(brute.cost)) ++binding;
  }
  EXPECT_GE(feasible, 16);
  EXPECT_GE(binding, 4);  // the light must bind in some instances, or nothing about time is tested
  // The Lagrangian passes alone miss plans off the lower convex hull of cost against arrival
  // time on such coarse grids (3 of these 22); the short-route search closes every one.
  EXPECT_EQ(exact, feasible);
}

// Without lights or binding time limits the relaxation is the problem itself: bound = plan.
TEST(DpCertificate, BoundEqualsPlanWithoutConstraints) {
  std::mt19937 rng(11);
  auto planner = std::make_unique<DpPlanner>();
  auto bound = std::make_unique<DualBound>();
  for (int trial = 0; trial < 6; ++trial) {
    const PlanningProblem p = tiny_problem(rng, 6, false);
    const PlanResult& r = planner->solve(p);
    ASSERT_EQ(r.status, PlanStatus::optimal);
    const BoundResult& b = bound->compute(p, r.cost.total, nullptr, nullptr);
    EXPECT_NEAR(b.bound, r.cost.total, tol(r.cost.total)) << "trial " << trial;
    EXPECT_NEAR(b.bound, reference::brute_force_green(p).cost, tol(r.cost.total)) << "trial " << trial;
  }
}

// A hand-made feasible plan: 400 m from 8 m/s, a light at 300 m green [60, 80) only reachable
// by slowing down. Driving 8 m/s, braking to 3.8 m/s and holding it reaches the light in green;
// its cost (evaluated step by step) must be ≥ the bound, and so must the planner's.
TEST(DpCertificate, BoundIsBelowAHandMadeFeasiblePlan) {
  PlanningProblem p;
  p.route_length_m = 400.0;
  p.ds_m = 1.0;
  p.speed_limit_mps = 12.0;
  p.t_max_s = 200.0;
  p.vehicle = testing::light_vehicle();
  p.motor_map = &testing::light_map();
  p.a_min_mps2 = -2.0;
  p.a_max_mps2 = 2.0;
  p.velocity_step_mps = 0.1;
  p.v0_mps = 8.0;
  (void)p.lights.resize(1);
  p.lights[0] = gw::model::SignalTiming{300.0, 20.0, 40.0, 0.0};  // green [0, 20), [60, 80), …
  p.weights = PlanningWeights{0.0, 1.0, 0.1, 1.0e6, 10.0};
  // Hand-made: 8 m/s for 100 m, −0.1 m/s per metre to 4 m/s, then 3.8 m/s (arrival ≈ 62 s).
  double cost = 0.0;
  double t = 0.0;
  double v = 8.0;
  double t_light = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double next = k < 100 ? 8.0 : std::max(3.8, 8.0 - 0.1 * (k - 99));
    const StepTerms s = step_terms(p, v, next);
    ASSERT_TRUE(s.valid);
    cost += weighted_cost(p.weights, s);
    t += s.dt_s;
    if (k + 1 == 300) t_light = t;
    v = next;
  }
  ASSERT_TRUE(p.lights[0].is_green(t_light)) << t_light;
  auto planner = std::make_unique<DpPlanner>();
  const PlanResult& r = planner->solve(p);
  ASSERT_EQ(r.status, PlanStatus::optimal);
  EXPECT_TRUE(r.lights[0].green);
  EXPECT_LE(r.cost.total, cost);  // the planner beats the hand-made plan
  auto bound = std::make_unique<DualBound>();
  const std::array<double, kMaxLights> a = planner->light_arrivals();
  const BoundResult& b = bound->compute(p, r.cost.total, planner->multipliers().data(), a.data());
  EXPECT_LE(b.bound, cost);
  EXPECT_LE(b.bound, r.cost.total + tol(r.cost.total));
  // The light binds: the bound is well above the free optimum (the relaxation is not trivial).
  PlanningProblem free = p;
  free.lights.clear();
  EXPECT_GT(b.bound, planner->solve(free).cost.total + 0.1);
  EXPECT_LT(route_dependent_gap(r.cost.total, b.bound, b.fixed_cost), 0.02);
}

// Generated instances 13 and 24 of the bench (a mid-route start with t_min at two or three
// lights, two of them close together): the inherited multipliers of a node's parent can leave
// its ascent far below the root, so each node keeps at least its parent's bound (its plans are
// a subset of the parent's). The bound is never below the relaxation without lights, and never
// above the planner's feasible plan.
TEST(DpCertificate, BoundIsMonotoneInTheBranchAndBound) {
  const std::vector<testing::GeneratedInstance> all =
      testing::generated_instances(gw::sim::load_scenario("paper-I"), gw::sim::load_scenario("paper-II"));
  auto planner = std::make_unique<DpPlanner>();
  auto bound = std::make_unique<DualBound>();
  for (const std::size_t i : {std::size_t{13}, std::size_t{24}}) {
    const PlanningProblem& p = all[i].problem;
    PlanningProblem free = p;
    free.lights.clear();
    free.t_min_s = nullptr;
    free.t_min_count = 0;
    const double root = bound->compute(free, 1e300, nullptr, nullptr).bound;
    const PlanResult& r = planner->solve(p);
    ASSERT_EQ(r.status, PlanStatus::optimal) << all[i].name;
    const std::array<double, kMaxLights> a = planner->light_arrivals();
    const BoundResult& b = bound->compute(p, r.cost.total, planner->multipliers().data(), a.data());
    ASSERT_TRUE(b.valid) << all[i].name;
    EXPECT_GE(b.bound, root - tol(root)) << all[i].name;
    EXPECT_LE(b.bound, r.cost.total + tol(r.cost.total)) << all[i].name;
  }
}

// Generated instances 5 and 13 of the bench: the free search meets each light in route order at
// the nearer edge of its red, and a later light then forces a long wait (instance 13: the
// second light 76 m behind the first, its next green 78 s later). The window rounds move the
// earlier light's window one cycle on, and the plan comes within the target of the bound
// (the free search alone ends 51 % and 86 % above it).
TEST(DpCertificate, WindowRoundsFindTheWindowsTheFreeSearchMisses) {
  const std::vector<testing::GeneratedInstance> all =
      testing::generated_instances(gw::sim::load_scenario("paper-I"), gw::sim::load_scenario("paper-II"));
  auto planner = std::make_unique<DpPlanner>();
  auto bound = std::make_unique<DualBound>();
  for (const std::size_t i : {std::size_t{5}, std::size_t{13}}) {
    const PlanningProblem& p = all[i].problem;
    const PlanResult& r = planner->solve(p);
    ASSERT_EQ(r.status, PlanStatus::optimal) << all[i].name;
    EXPECT_GT(planner->rounds(), 0) << all[i].name;
    for (int l = 0; l < static_cast<int>(r.lights.size()); ++l) EXPECT_TRUE(r.lights[static_cast<unsigned>(l)].green) << all[i].name;
    const std::array<double, kMaxLights> a = planner->light_arrivals();
    const BoundResult& b = bound->compute(p, r.cost.total, planner->multipliers().data(), a.data());
    EXPECT_LE(b.bound, r.cost.total + tol(r.cost.total)) << all[i].name;
    EXPECT_LE(route_dependent_gap(r.cost.total, b.bound, b.fixed_cost), 0.07) << all[i].name;
  }
}

// Generated instances 22, 35 and 49 of the bench: several lights bind at once, and the free
// search and the window rounds end off the edges (2.8 %, 24 % and 11 % above the bound). The
// dual round maximises the Lagrangian dual over the kept plan's windows and takes the pass
// with hard windows at its multipliers: within the 2 % target.
TEST(DpCertificate, DualRoundClosesCoupledLights) {
  const std::vector<testing::GeneratedInstance> all =
      testing::generated_instances(gw::sim::load_scenario("paper-I"), gw::sim::load_scenario("paper-II"));
  auto planner = std::make_unique<DpPlanner>();
  auto bound = std::make_unique<DualBound>();
  for (const std::size_t i : {std::size_t{22}, std::size_t{35}, std::size_t{49}}) {
    const PlanningProblem& p = all[i].problem;
    const PlanResult& r = planner->solve(p);
    ASSERT_EQ(r.status, PlanStatus::optimal) << all[i].name;
    for (int l = 0; l < static_cast<int>(r.lights.size()); ++l) EXPECT_TRUE(r.lights[static_cast<unsigned>(l)].green) << all[i].name;
    const std::array<double, kMaxLights> a = planner->light_arrivals();
    const BoundResult& b = bound->compute(p, r.cost.total, planner->multipliers().data(), a.data());
    EXPECT_LE(b.bound, r.cost.total + tol(r.cost.total)) << all[i].name;
    EXPECT_LE(route_dependent_gap(r.cost.total, b.bound, b.fixed_cost), 0.02)
        << all[i].name << ": cost " << r.cost.total << ", bound " << b.bound << ", " << planner->passes() << " passes, "
        << planner->rounds() << " rounds";
  }
}

// Every leader of both paper runs (vehicle 1 and each new leader the strategy produces, with
// its t_min from the predecessor): gap ≤ 2 % of the route-dependent cost.
TEST(DpCertificate, PaperLeadersMeetTheGapTarget) {
  int leaders = 0;
  for (const char* name : {"paper-I", "paper-II"}) {
    const gw::sim::Scenario s = gw::sim::load_scenario(name);
    gw::sim::PlatoonPlan plan = gw::sim::plan_platoon(s);
    for (std::size_t i = 0; i < plan.ecus.size(); ++i) {
      const EcuApp& e = *plan.ecus[i];
      if (!e.decision().leader) continue;
      const PlanningProblem& p = e.planning_problem();
      const std::string who = std::string(name) + " vehicle " + std::to_string(i + 1);
      auto planner = std::make_unique<DpPlanner>();
      const PlanResult& r = planner->solve(p);
      ASSERT_EQ(r.status, PlanStatus::optimal) << who;
      auto bound = std::make_unique<DualBound>();
      const std::array<double, kMaxLights> a = planner->light_arrivals();
      const BoundResult& b = bound->compute(p, r.cost.total, planner->multipliers().data(), a.data());
      EXPECT_LE(b.bound, r.cost.total + tol(r.cost.total)) << who;
      EXPECT_LE(route_dependent_gap(r.cost.total, b.bound, b.fixed_cost), 0.02) << who;
      EXPECT_GT(b.bound - b.fixed_cost, 1.0) << who;  // the route-dependent part is what is compared
      ++leaders;
    }
  }
  EXPECT_GE(leaders, 5);  // vehicle 1 of each run and the new leaders (paper-I 17, paper-II 13 and 16)
}

}  // namespace
}  // namespace gw::fw

// Optimality of the DP on instances small enough to enumerate every control sequence.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <random>

#include "firmware/planner/dp_planner.hpp"
#include "tests/planner/legacy/legacy_dp_planner.hpp"
#include "tests/planner/planner_fixtures.hpp"
#include "tests/planner/reference_dp.hpp"

namespace gw::fw {
namespace {

using testing::tiny_problem;

double rel_tol(double x) { return 1e-9 * (1.0 + std::abs(x)); }

// Without lights the cost does not depend on time, so the speed × time-class DP must find the
// exact minimum over all 7^6 = 117 649 speed sequences.
TEST(DpOptimality, EqualsBruteForceWithoutLights) {
  std::mt19937 rng(11);
  auto planner = std::make_unique<DpPlanner>();
  for (int trial = 0; trial < 8; ++trial) {
    const PlanningProblem p = tiny_problem(rng, 6, false);
    const reference::ReferenceResult brute = reference::brute_force(p);
    const PlanResult& r = planner->solve(p);
    ASSERT_TRUE(brute.feasible);
    ASSERT_EQ(r.status, PlanStatus::optimal) << "trial " << trial;
    EXPECT_NEAR(r.cost.total, brute.cost, rel_tol(brute.cost)) << "trial " << trial;
  }
}

// With a red light the exact (v, t) reference DP must equal the brute-force minimum, and the
// firmware DP can never beat it (it is a restriction of the same problem). On these 6-step
// routes the planner's exhaustive short-route search finds the optimum in all 12 (the passes
// alone miss one); the paper-route gap is measured by planner_bench.
TEST(DpOptimality, RedLightInstancesMatchBruteForce) {
  std::mt19937 rng(2024);
  auto planner = std::make_unique<DpPlanner>();
  int red_relevant = 0;
  int firmware_exact = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const PlanningProblem p = tiny_problem(rng, 6, true);
    const reference::ReferenceResult brute = reference::brute_force(p);
    const reference::ReferenceResult exact = reference::exact_vt_dp(p, 1e-3);
    PlanningProblem no_light = p;
    no_light.lights.clear();
    if (reference::brute_force(no_light).cost < brute.cost - 1e-9) ++red_relevant;
    ASSERT_TRUE(brute.feasible);
    EXPECT_NEAR(exact.cost, brute.cost, rel_tol(brute.cost)) << "trial " << trial;
    const PlanResult& r = planner->solve(p);
    EXPECT_GE(r.optimal_cost.total, brute.cost - rel_tol(brute.cost)) << "trial " << trial;
    EXPECT_LE(r.optimal_cost.total, brute.cost + 0.10 * (1.0 + std::abs(brute.cost))) << "trial " << trial;
    if (std::abs(r.optimal_cost.total - brute.cost) <= rel_tol(brute.cost)) ++firmware_exact;
  }
  // The light must actually bind in some instances, or this test proves nothing about time.
  EXPECT_GE(red_relevant, 3);
  EXPECT_EQ(firmware_exact, 12);
}

// The time-price-class planner the firmware used before (kept host-side for planner_bench)
// still equals its textbook loop bit for bit, so the bench compares against what shipped.
TEST(DpOptimality, LegacyPlannerEqualsItsTextbookReference) {
  std::mt19937 rng(5);
  auto planner = std::make_unique<legacy::TimeClassDpPlanner>();
  for (int trial = 0; trial < 6; ++trial) {
    const PlanningProblem p = tiny_problem(rng, 20, trial % 2 == 0);
    const reference::ReferenceResult ref = reference::textbook_dp(p);
    const PlanResult& r = planner->solve(p);
    ASSERT_TRUE(ref.feasible);
    EXPECT_EQ(r.optimal_cost.total, ref.cost) << "trial " << trial;  // bit for bit
  }
}

}  // namespace
}  // namespace gw::fw

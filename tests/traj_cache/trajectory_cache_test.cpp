#include <gtest/gtest.h>

#include <memory>

#include "firmware/traj_cache/plan_table.hpp"
#include "firmware/traj_cache/trajectory_cache.hpp"
#include "tests/planner/planner_fixtures.hpp"

namespace gw::fw {
namespace {

PlanningProblem base_problem() {
  PlanningProblem p;
  p.route_length_m = 2500.0;
  p.speed_limit_mps = 60.0 / 3.6;
  p.t_max_s = 1000.0;
  (void)p.lights.resize(2);
  p.lights[0] = gw::model::SignalTiming{600.0, 72.0, 88.0, 0.0};
  p.lights[1] = gw::model::SignalTiming{2000.0, 75.0, 95.0, 0.0};
  p.weights = PlanningWeights{0.0, 1.0, 0.1, 1e6, 50.0 / 3.6};
  p.vehicle = testing::light_vehicle();
  p.a_min_mps2 = -4.0;
  p.a_max_mps2 = 4.0;
  return p;
}

void fill(TrajectoryTable* t, double v) {
  const double vs[] = {v, v};
  const double ts[] = {0.0, 1.0 / v};
  const double as[] = {0.0, 0.0};
  ASSERT_EQ(t->assign(0.0, 1.0, 2, vs, ts, as, 1), TableError::ok);
}

TEST(PlanKey, EachInputChangesTheKey) {
  const PlanningProblem p = base_problem();
  const PlanKey k = make_plan_key(p, 1.0);
  PlanningProblem q = p;
  q.t0_s = 0.9;  // same 1 s departure bucket
  EXPECT_EQ(make_plan_key(q, 1.0), k);
  q.t0_s = 1.0;  // next bucket
  EXPECT_NE(make_plan_key(q, 1.0).inputs, k.inputs);
  q = p;
  q.vehicle.mass_kg = 1900.0;
  EXPECT_NE(make_plan_key(q, 1.0).inputs, k.inputs);
  q = p;
  q.weights.alpha = 1.0;
  EXPECT_NE(make_plan_key(q, 1.0).inputs, k.inputs);
  q = p;
  q.lights[1].offset_s = 5.0;  // SPaT change: both hashes move
  EXPECT_NE(make_plan_key(q, 1.0).spat, k.spat);
  EXPECT_NE(make_plan_key(q, 1.0).inputs, k.inputs);
  q = p;
  q.route_length_m = 2400.0;
  EXPECT_NE(make_plan_key(q, 1.0).inputs, k.inputs);
  EXPECT_EQ(make_plan_key(q, 1.0).spat, k.spat);
}

TEST(TrajectoryCache, HitsMissesAndLruEviction) {
  auto cache = std::make_unique<TrajectoryCache>();
  PlanKey keys[5];
  for (int i = 0; i < 5; ++i) keys[i] = PlanKey{100U + static_cast<unsigned>(i), 7U};
  EXPECT_EQ(cache->find(keys[0]), nullptr);  // miss 1
  for (int i = 0; i < 4; ++i) fill(cache->insert(keys[i]), 1.0 + i);
  EXPECT_EQ(cache->occupied(), 4);
  EXPECT_EQ(cache->counters().evictions, 0U);
  // Touch 0, 2, 3: key 1 becomes least recently used.
  ASSERT_NE(cache->find(keys[0]), nullptr);
  ASSERT_NE(cache->find(keys[2]), nullptr);
  ASSERT_NE(cache->find(keys[3]), nullptr);
  fill(cache->insert(keys[4]), 5.0);  // evicts key 1
  EXPECT_EQ(cache->counters().evictions, 1U);
  EXPECT_EQ(cache->find(keys[1]), nullptr);  // miss 2
  const TrajectoryTable* t4 = cache->find(keys[4]);
  ASSERT_NE(t4, nullptr);
  EXPECT_DOUBLE_EQ(t4->v_at(0), 5.0);
  EXPECT_DOUBLE_EQ(cache->find(keys[0])->v_at(0), 1.0);
  // Re-inserting a cached key reuses its slot: no eviction.
  fill(cache->insert(keys[2]), 9.0);
  EXPECT_EQ(cache->counters().evictions, 1U);
  EXPECT_DOUBLE_EQ(cache->find(keys[2])->v_at(0), 9.0);
  EXPECT_EQ(cache->counters().hits, 6U);  // finds of 0, 2, 3, 4, 0, 2
  EXPECT_EQ(cache->counters().misses, 2U);
}

TEST(TrajectoryCache, SpatChangeInvalidatesOtherSpatSlots) {
  auto cache = std::make_unique<TrajectoryCache>();
  fill(cache->insert(PlanKey{1, 50}), 1.0);
  fill(cache->insert(PlanKey{2, 50}), 2.0);
  fill(cache->insert(PlanKey{3, 60}), 3.0);
  EXPECT_EQ(cache->invalidate_spat(60), 2);
  EXPECT_EQ(cache->counters().invalidations, 2U);
  EXPECT_EQ(cache->find(PlanKey{1, 50}), nullptr);
  EXPECT_NE(cache->find(PlanKey{3, 60}), nullptr);
  EXPECT_EQ(cache->occupied(), 1);
  EXPECT_EQ(cache->invalidate_all(), 1);
  EXPECT_EQ(cache->counters().invalidations, 3U);
  EXPECT_EQ(cache->occupied(), 0);
}

TEST(TrajectoryCache, TableFromPlan) {
  auto plan = std::make_unique<PlanResult>();
  plan->status = PlanStatus::optimal;
  plan->point_count = 3;
  plan->s0_m = -6.5;
  plan->v_mps = {0.0, 2.0, 2.0};
  plan->t_s = {0.0, 1.0, 1.5};
  plan->a_mps2 = {2.0, 0.0, 0.0};
  auto table = std::make_unique<TrajectoryTable>();
  ASSERT_EQ(table_from_plan(*plan, table.get()), TableError::ok);
  EXPECT_EQ(table->count(), 3);
  EXPECT_EQ(table->status(), 1);
  EXPECT_NEAR(table->reference_at(-6.0).v_mps, 1.0, 1e-12);  // halfway 0 → 2
}

}  // namespace
}  // namespace gw::fw

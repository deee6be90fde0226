// MotionProfile ⇄ TrajectoryTable: exact to the table's resolutions, origin via the status byte.
#include <gtest/gtest.h>

#include <memory>

#include "firmware/ecu_node/profile_table.hpp"

namespace gw::fw {
namespace {

TEST(ProfileTable, RoundTripQuantisesToTableResolution) {
  auto p = std::make_unique<MotionProfile>();
  p->origin = ProfileOrigin::planned;
  p->point_count = 4;
  p->s0_m = -13.0;  // a queued follower starts before the route
  p->ds_m = 1.0;
  const double v[] = {0.0, 1.23456, 2.5, 3.0004};
  const double t[] = {0.0, 1.0006, 1.6, 1.9};
  const double a[] = {0.76, 1.5, 0.25, -0.0004};
  for (int k = 0; k < 4; ++k) {
    p->v_mps[static_cast<std::size_t>(k)] = v[k];
    p->t_s[static_cast<std::size_t>(k)] = t[k];
    p->a_mps2[static_cast<std::size_t>(k)] = a[k];
  }
  auto table = std::make_unique<TrajectoryTable>();
  ASSERT_EQ(table_from_profile(*p, PlanStatus::kOptimal, *table), TableError::kOk);
  EXPECT_EQ(table->status(), 1U);  // PlanStatus::kOptimal
  auto back = std::make_unique<MotionProfile>();
  ASSERT_EQ(profile_from_table(*table, *back), TableError::kOk);
  EXPECT_EQ(back->origin, ProfileOrigin::planned);
  EXPECT_EQ(back->point_count, 4);
  EXPECT_DOUBLE_EQ(back->s0_m, -13.0);
  EXPECT_DOUBLE_EQ(back->ds_m, 1.0);
  EXPECT_NEAR(back->v_mps[1], 1.235, 1e-12);  // 1.23456 → 1235 mm/s
  EXPECT_NEAR(back->v_mps[3], 3.000, 1e-12);  // 3.0004 → 3000 mm/s
  EXPECT_NEAR(back->t_s[1], 1.001, 1e-12);    // 1.0006 → 1001 ms
  EXPECT_NEAR(back->a_mps2[3], 0.0, 1e-12);   // −0.0004 → 0 mm/s²
  EXPECT_NEAR(back->a_mps2[0], 0.76, 1e-12);

  p->origin = ProfileOrigin::predicted;  // a follower's profile travels with status 0
  ASSERT_EQ(table_from_profile(*p, PlanStatus::kOptimal, *table), TableError::kOk);
  EXPECT_EQ(table->status(), 0U);
  ASSERT_EQ(profile_from_table(*table, *back), TableError::kOk);
  EXPECT_EQ(back->origin, ProfileOrigin::predicted);
}

TEST(ProfileTable, RejectsEmptyAndTooLong) {
  auto p = std::make_unique<MotionProfile>();
  auto table = std::make_unique<TrajectoryTable>();
  EXPECT_EQ(table_from_profile(*p, PlanStatus::kOptimal, *table), TableError::kBadLength);  // 0 points
  p->point_count = kMaxTablePoints + 1;
  EXPECT_EQ(table_from_profile(*p, PlanStatus::kOptimal, *table), TableError::kBadLength);
  auto out = std::make_unique<MotionProfile>();
  table->clear();
  EXPECT_EQ(profile_from_table(*table, *out), TableError::kEmpty);
}

}  // namespace
}  // namespace gw::fw

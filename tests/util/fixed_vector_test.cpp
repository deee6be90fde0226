// FixedVector: fills to its capacity, refuses the next element without changing, clears,
// iterates over exactly the elements held, resizes within its capacity, builds from a list.
#include <gtest/gtest.h>

#include "firmware/util/fixed_vector.hpp"

namespace gw::fw {
namespace {

TEST(FixedVector, FillsRefusesWhenFullAndClears) {
  FixedVector<int, 3> v;
  static_assert(FixedVector<int, 3>::capacity() == 3);
  EXPECT_TRUE(v.empty());
  EXPECT_TRUE(v.push_back(1));
  EXPECT_TRUE(v.push_back(2));
  EXPECT_TRUE(v.push_back(3));
  EXPECT_TRUE(v.full());
  EXPECT_FALSE(v.push_back(4));  // refused, nothing overwritten
  EXPECT_EQ(v.size(), 3U);
  int sum = 0;
  for (int x : v) sum += x;
  EXPECT_EQ(sum, 6);
  v[1] = 20;
  EXPECT_EQ(v.data()[1], 20);
  v.clear();
  EXPECT_TRUE(v.empty());
  EXPECT_EQ(v.begin(), v.end());
  EXPECT_TRUE(v.push_back(7));
  EXPECT_EQ(v[0], 7);
}

TEST(FixedVector, ResizesWithinItsCapacityAndBuildsFromAList) {
  FixedVector<double, 4> v = {1.0, 2.0};
  EXPECT_EQ(v.size(), 2U);
  EXPECT_EQ(v.back(), 2.0);
  EXPECT_TRUE(v.resize(4));  // grows with value-initialised elements
  EXPECT_EQ(v.size(), 4U);
  EXPECT_EQ(v[1], 2.0);
  EXPECT_EQ(v[3], 0.0);
  EXPECT_FALSE(v.resize(5));  // refused, unchanged
  EXPECT_EQ(v.size(), 4U);
  EXPECT_TRUE(v.resize(1));
  EXPECT_EQ(v.back(), 1.0);
  v[0] = 9.0;
  EXPECT_TRUE(v.resize(3));  // the elements past the old size start again from zero
  EXPECT_EQ(v[0], 9.0);
  EXPECT_EQ(v[1], 0.0);
  const FixedVector<int, 2> cut = {1, 2, 3};  // a longer list keeps the first N
  EXPECT_EQ(cut.size(), 2U);
  EXPECT_EQ(cut.back(), 2);
}

}  // namespace
}  // namespace gw::fw

// FixedVector: fills to its capacity, refuses the next element without changing, clears,
// iterates over exactly the elements held.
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

}  // namespace
}  // namespace gw::fw

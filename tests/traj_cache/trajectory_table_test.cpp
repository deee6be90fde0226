#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <memory>
#include <vector>

#include "firmware/traj_cache/crc32.hpp"
#include "firmware/traj_cache/trajectory_table.hpp"

namespace gw::fw {
namespace {

TEST(Crc32, CheckValueOfTheCatalogue) {
  const char* s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const std::uint8_t*>(s), 9), kCrc32Check);
  EXPECT_EQ(crc32(nullptr, 0), 0x00000000U);  // init ^ xorout
}

// Three points at s0 = 10 m, ds = 1 m.
std::unique_ptr<TrajectoryTable> small_table() {
  auto t = std::make_unique<TrajectoryTable>();
  const double v[] = {2.0, 3.0, 5.0};
  const double ts[] = {100.0, 100.4, 100.65};
  const double a[] = {2.5, 8.0, 0.0};
  EXPECT_EQ(t->assign(10.0, 1.0, 3, v, ts, a, 1), TableError::ok);
  return t;
}

TEST(TrajectoryTable, FixedPointResolution) {
  auto t = std::make_unique<TrajectoryTable>();
  const double v[] = {13.88888};
  const double ts[] = {12.3456};
  const double a[] = {-0.12345};
  ASSERT_EQ(t->assign(-6.5, 1.0, 1, v, ts, a, 1), TableError::ok);
  EXPECT_DOUBLE_EQ(t->v_at(0), 13.889);  // 0.001 m/s LSB
  EXPECT_DOUBLE_EQ(t->t_at(0), 12.346);  // 1 ms LSB
  EXPECT_DOUBLE_EQ(t->a_at(0), -0.123);  // 0.001 m/s² LSB
  EXPECT_DOUBLE_EQ(t->s0_m(), -6.5);
  const double bad_v[] = {70.0};  // > 65.535 m/s
  EXPECT_EQ(t->assign(0.0, 1.0, 1, bad_v, ts, a, 1), TableError::value_out_of_range);
  EXPECT_EQ(t->count(), 0);
}

TEST(TrajectoryTable, ReferenceAtInterpolates) {
  const auto t = small_table();
  // 10.25 m: between points 0 and 1 at f = 0.25 → v = 2 + 0.25·1 = 2.25, t = 100 + 0.25·0.4 = 100.1,
  // a held from step 0 = 2.5.
  Reference r = t->reference_at(10.25);
  ASSERT_TRUE(r.valid);
  EXPECT_NEAR(r.v_mps, 2.25, 1e-12);
  EXPECT_NEAR(r.t_s, 100.1, 1e-9);
  EXPECT_NEAR(r.a_mps2, 2.5, 1e-12);
  // 11.5 m: f = 0.5 in step 1 → v = 4, t = 100.525, a = 8.
  r = t->reference_at(11.5);
  EXPECT_NEAR(r.v_mps, 4.0, 1e-12);
  EXPECT_NEAR(r.t_s, 100.525, 1e-9);
  EXPECT_NEAR(r.a_mps2, 8.0, 1e-12);
  // Clamped at both ends.
  EXPECT_NEAR(t->reference_at(0.0).v_mps, 2.0, 1e-12);
  EXPECT_NEAR(t->reference_at(50.0).v_mps, 5.0, 1e-12);
  EXPECT_NEAR(t->reference_at(50.0).t_s, 100.65, 1e-9);
  EXPECT_FALSE(TrajectoryTable{}.reference_at(1.0).valid);
}

TEST(TrajectoryTable, SerialisedBytesAndRoundTrip) {
  const auto t = small_table();
  std::array<std::uint8_t, 64> buf{};
  std::size_t n = 0;
  ASSERT_EQ(t->serialize(buf.data(), buf.size(), &n), TableError::ok);
  EXPECT_EQ(n, 20U + 3U * 6U + 4U);
  // Header: magic, version 1, status 1, count 3, s0 = 10000 mm, ds = 1000 mm, t0 = 100000 ms.
  const std::uint8_t header[] = {'G', 'W', 'T', 'T', 1, 1, 3, 0, 0x10, 0x27, 0, 0, 0xE8, 0x03, 0, 0, 0xA0, 0x86, 0x01, 0};
  EXPECT_EQ(std::memcmp(buf.data(), header, sizeof header), 0);
  // Point 1: v = 3000 mm/s (0x0BB8), a = 8000 (0x1F40), Δt = 400 ms (0x0190).
  const std::uint8_t p1[] = {0xB8, 0x0B, 0x40, 0x1F, 0x90, 0x01};
  EXPECT_EQ(std::memcmp(buf.data() + 26, p1, sizeof p1), 0);
  const std::uint32_t crc = crc32(buf.data(), n - 4);
  EXPECT_EQ(buf[n - 4] | (buf[n - 3] << 8) | (buf[n - 2] << 16) | (static_cast<std::uint32_t>(buf[n - 1]) << 24), crc);
  auto back = std::make_unique<TrajectoryTable>();
  ASSERT_EQ(back->deserialize(buf.data(), n), TableError::ok);
  EXPECT_TRUE(*back == *t);
  EXPECT_DOUBLE_EQ(back->t_at(2), 100.65);
}

TEST(TrajectoryTable, DetectsCorruptionVersionAndLength) {
  const auto t = small_table();
  std::array<std::uint8_t, 64> buf{};
  std::size_t n = 0;
  ASSERT_EQ(t->serialize(buf.data(), buf.size(), &n), TableError::ok);
  auto back = std::make_unique<TrajectoryTable>();
  for (std::size_t byte = 20; byte < n; ++byte) {  // any single bit flip in points or CRC
    auto bad = buf;
    bad[byte] ^= 0x10;
    EXPECT_EQ(back->deserialize(bad.data(), n), TableError::crc_mismatch) << byte;
    EXPECT_EQ(back->count(), 0);
  }
  auto v2 = buf;
  v2[4] = 2;
  EXPECT_EQ(back->deserialize(v2.data(), n), TableError::version_mismatch);
  auto magic = buf;
  magic[0] = 'X';
  EXPECT_EQ(back->deserialize(magic.data(), n), TableError::bad_magic);
  EXPECT_EQ(back->deserialize(buf.data(), n - 1), TableError::buffer_too_small);
  EXPECT_EQ(back->deserialize(buf.data(), n + 1), TableError::bad_length);
  EXPECT_EQ(t->serialize(buf.data(), n - 1, &n), TableError::buffer_too_small);
}

TEST(TrajectoryTable, FullRouteSize) {
  EXPECT_EQ(serialized_table_size(2501), 15030U);  // 20 + 6·2501 + 4
  std::vector<double> v(2501, 13.0), ts(2501), a(2501, 0.0);
  for (std::size_t k = 0; k < ts.size(); ++k) ts[k] = static_cast<double>(k) / 13.0;
  auto t = std::make_unique<TrajectoryTable>();
  ASSERT_EQ(t->assign(0.0, 1.0, 2501, v.data(), ts.data(), a.data(), 1), TableError::ok);
  std::vector<std::uint8_t> buf(kMaxSerializedTableBytes);
  std::size_t n = 0;
  ASSERT_EQ(t->serialize(buf.data(), buf.size(), &n), TableError::ok);
  EXPECT_EQ(n, 15030U);
  auto back = std::make_unique<TrajectoryTable>();
  ASSERT_EQ(back->deserialize(buf.data(), n), TableError::ok);
  EXPECT_TRUE(*back == *t);
  EXPECT_DOUBLE_EQ(back->t_at(2500), 192.308);  // 2500/13 = 192.3077 → 192 308 ms
}

}  // namespace
}  // namespace gw::fw

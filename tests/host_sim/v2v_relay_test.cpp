// V2V relay: delivery tick, latency/jitter in whole ticks, seeded loss, outage window.
#include <gtest/gtest.h>

#include "can_dbc/greenwave_dbc.hpp"
#include "sim_host/host_sim/v2v_relay.hpp"

namespace gw::sim {
namespace {

hal::CanFrame beacon(std::uint8_t tag) {
  hal::CanFrame f;
  f.id = dbc::V2vBeaconTx::kId;
  f.len = 8;
  f.data[7] = tag;
  return f;
}

TEST(V2vRelay, ZeroLatencyDeliversBeforeTheNextSyncToTheSuccessorOnlyAsRx) {
  V2vRelay r(3, V2vLinkConfig{}, 0.01);
  r.on_transmit(0, beacon(0xAB), 40, 0.4);
  EXPECT_TRUE(r.due(1, 40).empty());  // not in the tick it was sent
  const auto d = r.due(1, 41);
  ASSERT_EQ(d.size(), 1U);
  EXPECT_EQ(d[0].id, dbc::V2vBeaconRx::kId);  // 0x300 -> 0x301, bytes unchanged
  EXPECT_EQ(d[0].data[7], 0xAB);
  EXPECT_TRUE(r.due(2, 41).empty());
  r.on_transmit(2, beacon(1), 41, 0.41);  // the last vehicle has no successor
  EXPECT_EQ(r.sent(), 1U);
}

TEST(V2vRelay, LatencyAddsRoundedTicks) {
  V2vLinkConfig c;
  c.latency_s = 0.034;  // 3.4 ticks -> 3: due at 10 + 1 + 3 = 14
  V2vRelay r(2, c, 0.01);
  r.on_transmit(0, beacon(1), 10, 0.1);
  EXPECT_TRUE(r.due(1, 13).empty());
  EXPECT_EQ(r.due(1, 14).size(), 1U);
}

TEST(V2vRelay, SameSeedSameLossesAndRoughlyTheConfiguredRate) {
  V2vLinkConfig c;
  c.loss = 0.25;
  c.jitter_s = 0.05;
  c.seed = 99;
  V2vRelay a(2, c, 0.01), b(2, c, 0.01);
  std::vector<long> da, db;
  for (long t = 0; t < 4000; ++t) {
    a.on_transmit(0, beacon(static_cast<std::uint8_t>(t)), t, 0.0);
    b.on_transmit(0, beacon(static_cast<std::uint8_t>(t)), t, 0.0);
    da.push_back(static_cast<long>(a.due(1, t).size()));
    db.push_back(static_cast<long>(b.due(1, t).size()));
  }
  EXPECT_EQ(da, db);
  EXPECT_EQ(a.lost(), b.lost());
  // 4000 draws at p = 0.25: mean 1000, sd = sqrt(4000·0.25·0.75) ≈ 27; ±5 sd.
  EXPECT_GT(a.lost(), 1000U - 137U);
  EXPECT_LT(a.lost(), 1000U + 137U);
  c.seed = 100;
  V2vRelay other(2, c, 0.01);
  for (long t = 0; t < 4000; ++t) other.on_transmit(0, beacon(0), t, 0.0);
  EXPECT_NE(other.lost(), a.lost());
}

TEST(V2vRelay, OutageWindowLosesEveryBeaconSentInsideIt) {
  V2vLinkConfig c;
  c.loss_window_start_s = 1.0;
  c.loss_window_end_s = 2.0;
  V2vRelay r(2, c, 0.01);
  for (long t = 0; t < 300; t += 10) r.on_transmit(0, beacon(0), t, static_cast<double>(t) * 0.01);
  // Beacons at 0, 0.1, … 2.9 s: those at 1.0 … 1.9 s (10 of 30) are lost.
  EXPECT_EQ(r.sent(), 30U);
  EXPECT_EQ(r.lost(), 10U);
}

TEST(SplitMix64, ReferenceSequence) {
  // First outputs of SplitMix64 seeded with 0 (reference implementation of Steele et al.).
  SplitMix64 g(0);
  EXPECT_EQ(g.next(), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(g.next(), 0x6E789E6AA1B965F4ULL);
}

}  // namespace
}  // namespace gw::sim

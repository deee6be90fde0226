// Round trip of every DBC message through the typed codecs (via the generic physical-value
// access, which calls the typed pack/unpack): pack -> unpack returns each value within half a
// resolution step, and re-packing gives the same bytes.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <string>

#include "can_dbc/greenwave_dbc.hpp"

namespace gw::dbc {
namespace {

constexpr std::size_t kMaxSignals = 16;

TEST(DbcRoundTrip, EveryMessageRandomValuesInRange) {
  std::mt19937_64 rng(20260205);
  for (const MessageInfo& msg : kMessages) {
    ASSERT_LE(msg.signal_count, kMaxSignals);
    for (int iter = 0; iter < 2000; ++iter) {
      std::array<double, kMaxSignals> in{};
      for (std::size_t s = 0; s < msg.signal_count; ++s) {
        const SignalInfo& sig = msg.signals[s];
        std::uniform_int_distribution<std::int64_t> raw(sig.raw_min, sig.raw_max);
        // Include the extremes of the range on the first iterations.
        const std::int64_t r = iter == 0 ? sig.raw_min : iter == 1 ? sig.raw_max : raw(rng);
        in[s] = static_cast<double>(r) * sig.factor + sig.offset;
      }
      std::uint8_t bytes[64] = {};
      ASSERT_EQ(pack_physical(msg.id, in.data(), msg.signal_count, bytes), Status::ok) << msg.name;
      std::array<double, kMaxSignals> out{};
      ASSERT_EQ(unpack_physical(msg.id, bytes, msg.dlc, out.data(), out.size()), Status::ok) << msg.name;
      for (std::size_t s = 0; s < msg.signal_count; ++s) {
        EXPECT_LE(std::fabs(out[s] - in[s]), msg.signals[s].factor / 2) << msg.name << "." << msg.signals[s].name;
      }
      std::uint8_t again[64] = {};
      ASSERT_EQ(pack_physical(msg.id, out.data(), msg.signal_count, again), Status::ok);
      for (int b = 0; b < msg.dlc; ++b) {
        ASSERT_EQ(again[b], bytes[b]) << msg.name << " byte " << b;
      }
    }
  }
}

TEST(DbcRoundTrip, TableMatchesTheDbc) {
  EXPECT_EQ(kMessageCount, 36U);  // 21 + SecOC (V2vAuthTx/Rx, SpatAuth0..7, SecOcDiag) + platoon (PlatoonRoundTx/Rx, PlatoonReportTx/Rx)
  EXPECT_EQ(PlatoonRoundTx::kId, 0x620U);  // docs/platoon_leader.md: event frames, no E2E
  EXPECT_EQ(PlatoonReportRx::kId, 0x623U);
  EXPECT_EQ(PlatoonReportRx::kCycleTimeMs, 0U);
  EXPECT_EQ(kBitrate, 500000U);
  EXPECT_EQ(SimSync::kId, 0x010U);
  EXPECT_EQ(VehicleState::kId, 0x100U);
  EXPECT_EQ(VehicleState::kCycleTimeMs, 10U);
  EXPECT_EQ(V2vBeaconTx::kCycleTimeMs, 100U);
  EXPECT_EQ(V2vBeaconTx::kE2eDataId, V2vBeaconRx::kE2eDataId);  // relayed unchanged, E2E end to end
  EXPECT_EQ(SpatLight7::kId, 0x407U);
  EXPECT_EQ(SpatLight7::kE2eDataId, 0x1407U);
  EXPECT_EQ(SpeedCommand::kE2eTimeoutMs, 50U);  // 5 cycles x 10 ms
  EXPECT_FALSE(EcuStatus::kHasE2e);
  EXPECT_TRUE(IsoTpPlanRx::kIsIsoTp);
  EXPECT_EQ(SpatAuth7::kId, 0x417U);  // SecOC cryptographic PDUs carry no E2E (the MAC covers them)
  EXPECT_FALSE(SpatAuth7::kHasE2e);
  EXPECT_EQ(kMessages[V2vAuthTx::kIndex].sender, Node::ecu);
  EXPECT_EQ(kMessages[SecOcDiag::kIndex].sender, Node::ecu);
  EXPECT_EQ(find_message_index(0x123), -1);
  EXPECT_EQ(find_message_index(0x200), static_cast<int>(SpeedCommand::kIndex));
  EXPECT_EQ(kMessages[SpeedCommand::kIndex].sender, Node::ecu);
  EXPECT_EQ(kMessages[SpeedCommand::kIndex].receivers, 1U << static_cast<unsigned>(Node::host));
}

TEST(DbcRoundTrip, GeneratedHeaderCarriesTheBanner) {
  std::ifstream f(GW_GENERATED_DBC_HEADER);
  ASSERT_TRUE(f.good());
  std::string head((std::istreambuf_iterator<char>(f)), {});
  head.resize(400);
  EXPECT_NE(head.find("GENERATED FILE"), std::string::npos);
  EXPECT_NE(head.find("DO NOT EDIT"), std::string::npos);
  EXPECT_NE(head.find("can_dbc/greenwave.dbc"), std::string::npos);
  EXPECT_NE(head.find("tools/dbc_codegen/dbc_codegen.py"), std::string::npos);
}

}  // namespace
}  // namespace gw::dbc

// Worst-case channel load (SPEC 3.4): < 50 % at 500 kbit/s with the default rates and with
// V2V at the control rate. Expected figures are worked out by hand from the DBC.
#include <gtest/gtest.h>

#include "tools/busload/busload.hpp"

namespace gw::tools {
namespace {

TEST(Busload, CanbusloadFrameLength) {
  EXPECT_EQ(worst_case_frame_bits(8, false), 135U);  // 55 + 80
  EXPECT_EQ(worst_case_frame_bits(0, false), 55U);
  EXPECT_EQ(worst_case_frame_bits(8, true), 160U);  // 80 + 80
}

// The unauthenticated channel (no SecOC frames), as without [secoc] in the scenario.
ChannelConfig plain() {
  ChannelConfig c;
  c.secoc = false;
  return c;
}

TEST(Busload, DefaultRatesStayUnderHalf) {
  const ChannelLoad load = channel_load(plain());
  // Control: SimSync, EcuTickDone, VehicleState, Radar, SpeedCommand at 100 Hz -> 5*100*135 = 67500
  // V2V tx + rx at 10 Hz -> 2700; SPaT 2 lights at 10 Hz -> 2700; EcuStatus 10 Hz -> 1350;
  // EcuDiag 1 Hz -> 135.
  EXPECT_DOUBLE_EQ(load.bits_per_s, 74385.0);
  EXPECT_DOUBLE_EQ(load.load_percent, 14.877);
  EXPECT_LT(load.load_percent, 50.0);
}

TEST(Busload, V2vAtControlRateStaysUnderHalf) {
  ChannelConfig c = plain();
  c.v2v_rate_hz = 100.0;
  const ChannelLoad load = channel_load(c);
  EXPECT_DOUBLE_EQ(load.bits_per_s, 74385.0 - 2700.0 + 27000.0);  // 98685
  EXPECT_NEAR(load.load_percent, 19.737, 1e-9);
  EXPECT_LT(load.load_percent, 50.0);
}

TEST(Busload, PlanTransferInBothDirectionsStaysUnderHalf) {
  ChannelConfig c = plain();
  c.v2v_rate_hz = 100.0;
  c.spat_lights = 8;
  c.iso_tp_transfer = true;  // STmin 5 ms, BS 8: data 2*200*135 = 54000, FC 2*25*135 = 6750
  const ChannelLoad load = channel_load(c);
  EXPECT_NEAR(load.bits_per_s, 98685.0 + 6.0 * 1350.0 + 54000.0 + 6750.0, 1e-6);  // 167535
  EXPECT_NEAR(load.load_percent, 33.507, 1e-9);
  EXPECT_LT(load.load_percent, 50.0);
}

TEST(Busload, LightsBeyondTheConfiguredCountAreAbsent) {
  ChannelConfig c = plain();
  c.spat_lights = 0;
  EXPECT_DOUBLE_EQ(channel_load(c).bits_per_s, 74385.0 - 2700.0);
}

// SecOC (docs/secoc.md): one 8-byte cryptographic PDU per SPaT and per beacon, SecOcDiag 1 Hz.
TEST(Busload, SecOcFramesAndTheWorstCaseStayUnderHalf) {
  const ChannelLoad load = channel_load(ChannelConfig{});
  // + V2vAuthTx/Rx 2*10*135 = 2700, SpatAuth 2 lights 2700, SecOcDiag 135.
  EXPECT_DOUBLE_EQ(load.bits_per_s, 74385.0 + 2700.0 + 2700.0 + 135.0);  // 79920
  EXPECT_NEAR(load.load_percent, 15.984, 1e-9);
  ChannelConfig c;
  c.v2v_rate_hz = 100.0;
  c.spat_lights = 8;
  c.iso_tp_transfer = true;
  const ChannelLoad worst = channel_load(c);
  EXPECT_NEAR(worst.bits_per_s, 167535.0 + 27000.0 + 10800.0 + 135.0, 1e-6);  // 205470
  EXPECT_NEAR(worst.load_percent, 41.094, 1e-9);
  EXPECT_LT(worst.load_percent, 50.0);
}

}  // namespace
}  // namespace gw::tools

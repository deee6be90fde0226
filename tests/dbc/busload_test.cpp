// Worst-case channel load (docs/spec.md §3.4): < 50 % at 500 kbit/s with the default rates and with
// V2V at the control rate. Expected figures are worked out by hand from the DBC.
#include <gtest/gtest.h>

#include <string>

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

// CAN FD frame lengths, worked by hand from the fields of include/linux/can/length.h.
TEST(Busload, CanFdFrameLength) {
  // 64 bytes, 11-bit ID, no BRS: L = 22 + 512 = 534, stuffed 534 + 533/4 = 667, + CRC21
  // field 33, + 12 = 712 (the kernel's "CAN-FD SFF bitstuffing" maximum).
  EXPECT_EQ(worst_case_fd_frame_bits(64, false, false).nominal, 712U);
  EXPECT_EQ(worst_case_fd_frame_bits(64, false, false).data, 0U);
  EXPECT_EQ(worst_case_fd_frame_bits(64, true, false).nominal, 736U);  // 29-bit: 553 -> 691, + 33 + 12
  // BRS: SOF..BRS 17 bits stuffed to 21, + 12 at the nominal rate; 667 - 21 + 33 = 679 data bits.
  const FdFrameBits b = worst_case_fd_frame_bits(64, false, true);
  EXPECT_EQ(b.nominal, 33U);
  EXPECT_EQ(b.data, 679U);
  // At 500 kbit/s / 2 Mbit/s: 33 + 679 / 4 = 202.75 nominal bit times (405.5 us).
  EXPECT_DOUBLE_EQ(fd_frame_nominal_equivalent(b, 500000, 2000000), 202.75);
  // 8 bytes: L = 86 -> 107, CRC17 field 28: nominal 33, data 107 - 21 + 28 = 114.
  EXPECT_EQ(worst_case_fd_frame_bits(8, false, true).data, 114U);
  // Classic: the same stuffing rule gives canbusload's 55 + 10 n for 11-bit IDs.
  for (unsigned n = 0; n <= 8; ++n) EXPECT_EQ(stuffed_bits(35U + 8U * n) + 12U, worst_case_frame_bits(n, false)) << n;
}

TEST(Busload, BitRatesComeFromTheDbc) {
  const ChannelConfig c;
  EXPECT_EQ(c.bitrate, dbc::kBitrate);
  EXPECT_EQ(c.data_bitrate, dbc::kDataBitrate);
  EXPECT_EQ(dbc::kDataBitrate, 2000000U);  // GwDataBitrate as the DBC sets it
}

// The plan transfer over CAN FD: IsoTpPlanRx/Tx as 64-byte CAN FD frames with BRS, flow control
// as 8-byte CAN FD frames. At STmin 2 ms in both directions it would exceed the 50 % budget
// (default rates with SecOC 79 920 bit/s + 2 * 500 * 202.75 = 282 670 bit/s = 56.5 %); at
// STmin 3 ms it stays below (215 087 bit/s = 43.0 %), the same share as classic CAN at 2 ms
// (2 * 500 * 135 = 135 000 bit/s of ISO-TP).
TEST(Busload, PlanTransferOverCanFd) {
  ChannelConfig c;
  c.iso_tp_transfer = true;
  c.iso_tp_fd = true;
  c.iso_tp_block_size = 0;
  c.iso_tp_stmin_ms = 2.0;
  ChannelLoad load = channel_load(c);
  EXPECT_NEAR(load.bits_per_s, 79920.0 + 2.0 * 500.0 * 202.75, 1e-6);
  EXPECT_GT(load.load_percent, 50.0);
  c.iso_tp_stmin_ms = 3.0;
  load = channel_load(c);
  EXPECT_NEAR(load.bits_per_s, 79920.0 + 2.0 * (1000.0 / 3.0) * 202.75, 1e-6);
  EXPECT_NEAR(load.load_percent, 43.017, 1e-3);
  c.iso_tp_fd = false;
  c.iso_tp_stmin_ms = 2.0;
  EXPECT_NEAR(channel_load(c).bits_per_s, 79920.0 + 2.0 * 500.0 * 135.0, 1e-6);
  for (const MessageLoad& m : channel_load(c).messages) {
    if (m.name == std::string("IsoTpPlanTx")) {
      EXPECT_FALSE(m.fd);
      EXPECT_EQ(m.frame_len, 8U);
    }
  }
  // Without BRS every bit is at 500 kbit/s: 712 bit times per 64-byte frame.
  c.iso_tp_fd = true;
  c.brs = false;
  EXPECT_NEAR(channel_load(c).bits_per_s, 79920.0 + 2.0 * 500.0 * 712.0, 1e-6);
}

}  // namespace
}  // namespace gw::tools

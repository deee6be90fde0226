// Bit-level checks of the generated codecs against bytes worked out by hand from the DBC
// (Intel @1: start = LSB, ascending; Motorola @0: start = MSB, sawtooth numbering).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"

namespace gw::dbc {
namespace {

using Bytes = std::array<std::uint8_t, 8>;

template <class Msg>
Bytes packed(const Msg& m) {
  Bytes b{};
  EXPECT_EQ(pack(m, b.data()), Status::ok);
  return b;
}

TEST(DbcBits, VehicleStateIntelSignedAcrossBytes) {
  VehicleState m;
  m.speed = 12.34;      // raw 1234 = 0x4D2 at 16..27: byte2 = 0xD2, byte3 low nibble = 0x4
  m.accel = -0.01;      // raw -1 = 0x7FF (11 bits) at 28..38: byte3 high nibble 0xF, byte4 = 0x7F
  m.position = -200.0;  // raw -20000 -> 2^24 - 20000 = 0xFFB1E0 at 40..63, little-endian E0 B1 FF
  EXPECT_EQ(packed(m), (Bytes{0x00, 0x00, 0xD2, 0xF4, 0x7F, 0xE0, 0xB1, 0xFF}));
  VehicleState back;
  ASSERT_EQ(unpack(packed(m).data(), 8, back), Status::ok);
  EXPECT_NEAR(back.speed, 12.34, 1e-9);
  EXPECT_NEAR(back.accel, -0.01, 1e-9);
  EXPECT_NEAR(back.position, -200.0, 1e-9);
}

TEST(DbcBits, RadarMotorolaSignedThirteenBits) {
  Radar m;
  m.valid = Valid::valid;  // bit 12 -> byte1 = 0x10
  m.gap = 250.0;                 // raw 25000 = 0x61A8: byte2 = 0xA8, byte3 = 0x61
  m.rel_speed = -40.0;           // raw -4000 -> 8192 - 4000 = 0x1060; MSB at byte4 bit4:
                                 // byte4 bits 4..0 = 0x1060 >> 8 = 0x10, byte5 = 0x60
  EXPECT_EQ(packed(m), (Bytes{0x00, 0x10, 0xA8, 0x61, 0x10, 0x60, 0x00, 0x00}));
  m.rel_speed = -0.01;  // raw -1 = 0x1FFF: byte4 = 0x1F, byte5 = 0xFF
  EXPECT_EQ(packed(m)[4], 0x1F);
  EXPECT_EQ(packed(m)[5], 0xFF);
  m.rel_speed = 1.0;  // raw 100 = 0x0064: byte4 = 0x00, byte5 = 0x64
  EXPECT_EQ(packed(m)[4], 0x00);
  EXPECT_EQ(packed(m)[5], 0x64);
  Radar back;
  const Bytes wire{0x00, 0x10, 0xA8, 0x61, 0x10, 0x60, 0x00, 0x00};
  ASSERT_EQ(unpack(wire.data(), 8, back), Status::ok);
  EXPECT_NEAR(back.rel_speed, -40.0, 1e-9);
  EXPECT_NEAR(back.gap, 250.0, 1e-9);
}

TEST(DbcBits, V2vBeaconMotorolaWithOffsetAndIntelAcrossNibbles) {
  V2vBeaconTx m;
  m.role = Role::follower;  // bits 12..13 = 01 -> byte1 |= 0x10
  m.plan_id = 11;                       // 0b1011 at 14..17: bits 14,15 = 11 -> byte1 |= 0xC0; bit 17 = 1 -> byte2 = 0x02
  m.input = -5.0;                       // raw -500 -> 1024 - 500 = 524 at 18..27:
                                        // low 6 bits 12 -> byte2 |= 12 << 2 = 0x30; 524 >> 6 = 8 -> byte3 = 0x08
  m.position = 0.0;                     // raw (0 + 200) / 0.1 = 2000 = 0x07D0, big-endian bytes 6..7
  EXPECT_EQ(packed(m), (Bytes{0x00, 0xD0, 0x32, 0x08, 0x00, 0x00, 0x07, 0xD0}));
  m.position = 6353.5;  // raw 65535
  EXPECT_EQ(packed(m)[6], 0xFF);
  EXPECT_EQ(packed(m)[7], 0xFF);
  m.position = -200.0;  // raw 0
  EXPECT_EQ(packed(m)[6], 0x00);
  EXPECT_EQ(packed(m)[7], 0x00);
}

TEST(DbcBits, SpatLightMotorolaDurationsAtOddBitPositions) {
  SpatLight0 m;
  m.phase = Phase::green;  // bits 12..13 = 01 -> byte1 |= 0x10
  m.time_to_change = 12.3;           // raw 123 at 14..24: bits 14,15 = 0b11 -> byte1 |= 0xC0;
                                     // 123 >> 2 = 30 -> byte2 = 0x1E; bit 24 = 0
  m.stop_line_position = 600;        // at 25..38: 600 & 127 = 88 -> byte3 = 88 << 1 = 0xB0; 600 >> 7 = 4 -> byte4
  m.green_duration = 72.0;           // raw 720 (11 bits), MSB at byte5 bit7: byte5 = 720 >> 3 = 0x5A, byte6 bits 7..5 = 0
  m.red_duration = 88.0;             // raw 880, MSB at byte6 bit4: byte6 bits 4..0 = 880 >> 6 = 0x0D,
                                     // byte7 bits 7..2 = (880 & 63) << 2 = 0xC0
  EXPECT_EQ(packed(m), (Bytes{0x00, 0xD0, 0x1E, 0xB0, 0x04, 0x5A, 0x0D, 0xC0}));
  SpatLight0 back;
  const Bytes wire = packed(m);
  ASSERT_EQ(unpack(wire.data(), 8, back), Status::ok);
  EXPECT_NEAR(back.green_duration, 72.0, 1e-9);
  EXPECT_NEAR(back.red_duration, 88.0, 1e-9);
  EXPECT_NEAR(back.time_to_change, 12.3, 1e-9);
  EXPECT_EQ(back.stop_line_position, 600);
}

TEST(DbcBits, SimSyncThirtyTwoBitTickLittleEndian) {
  SimSync m;
  m.tick = 0xDEADBEEFU;
  m.period_ms = 10;
  m.command = SimSyncCommand::stop;  // bits 40..41 = 01
  EXPECT_EQ(packed(m), (Bytes{0xEF, 0xBE, 0xAD, 0xDE, 0x0A, 0x01, 0x00, 0x00}));
}

TEST(DbcBits, RuntimeHelpersOnSingleBitsAndByteBoundaries) {
  std::uint8_t d[8] = {};
  detail::insert_motorola(d, 7, 16, 0xABCD);  // byte-aligned big-endian: AB CD
  EXPECT_EQ(d[0], 0xAB);
  EXPECT_EQ(d[1], 0xCD);
  EXPECT_EQ(detail::extract_motorola(d, 7, 16), 0xABCDU);
  EXPECT_EQ(detail::extract_intel(d, 0, 16), 0xCDABU);  // same bytes read little-endian
  std::uint8_t e[8] = {};
  detail::insert_motorola(e, 0, 2, 0b10);  // MSB at byte0 bit0, LSB continues at byte1 bit7
  EXPECT_EQ(e[0], 0x01);
  EXPECT_EQ(e[1], 0x00);
  detail::insert_motorola(e, 0, 2, 0b01);
  EXPECT_EQ(e[0], 0x00);
  EXPECT_EQ(e[1], 0x80);
  EXPECT_EQ(detail::sign_extend(0x1000, 13), -4096);
  EXPECT_EQ(detail::sign_extend(0x0FFF, 13), 4095);
  EXPECT_EQ(detail::to_field(-1, 13), 0x1FFFU);
}

TEST(DbcBits, PackClearsUnusedBits) {
  Bytes b;
  b.fill(0xFF);
  EcuTickDone m;
  ASSERT_EQ(pack(m, b.data()), Status::ok);
  EXPECT_EQ(b, (Bytes{}));
}

}  // namespace
}  // namespace gw::dbc

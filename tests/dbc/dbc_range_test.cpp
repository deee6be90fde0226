// Range checks: pack refuses values outside [min, max] (after rounding to a step) and NaN;
// unpack refuses raw values outside the range, undefined enumerators and wrong lengths.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "can_dbc/greenwave_dbc.hpp"

namespace gw::dbc {
namespace {

TEST(DbcRange, IsInRangeUsesTheRoundedStep) {
  EXPECT_TRUE(vehicle_state::speed_is_in_range(40.95));
  EXPECT_TRUE(vehicle_state::speed_is_in_range(40.954));   // rounds to raw 4095 = 40.95
  EXPECT_FALSE(vehicle_state::speed_is_in_range(40.956));  // rounds to raw 4096 > 4095
  EXPECT_FALSE(vehicle_state::speed_is_in_range(-0.01));
  EXPECT_FALSE(vehicle_state::speed_is_in_range(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(vehicle_state::speed_is_in_range(std::numeric_limits<double>::infinity()));
  EXPECT_TRUE(vehicle_state::position_is_in_range(-200.0));
  EXPECT_FALSE(vehicle_state::position_is_in_range(-200.01));
  EXPECT_TRUE(vehicle_state::position_is_in_range(10000.0));
  EXPECT_FALSE(vehicle_state::position_is_in_range(10000.01));
  EXPECT_FALSE(sim_sync::period_ms_is_in_range(0));  // [1|255]
  EXPECT_FALSE(vehicle_state::e2e_counter_is_in_range(15));
  EXPECT_FALSE(speed_command::mode_is_in_range(static_cast<Mode>(5)));
  EXPECT_TRUE(speed_command::mode_is_in_range(Mode::safe_stop));
}

TEST(DbcRange, PackRejectsAndLeavesOutputUntouched) {
  std::uint8_t b[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  SpeedCommand m;
  m.desired_accel = 8.001;  // max 8 m/s^2
  EXPECT_EQ(pack(m, b), Status::out_of_range);
  EXPECT_EQ(b[0], 1);
  EXPECT_EQ(b[7], 8);
  m.desired_accel = -8.0;
  m.mode = static_cast<Mode>(7);
  EXPECT_EQ(pack(m, b), Status::out_of_range);
  m.mode = Mode::cacc;
  EXPECT_EQ(pack(m, b), Status::ok);
  EXPECT_EQ(pack(m, nullptr), Status::null_data);
  SimSync s;  // period_ms defaults to its minimum 1, which is valid
  EXPECT_EQ(s.period_ms, 1);
  EXPECT_EQ(pack(s, b), Status::ok);
}

TEST(DbcRange, UnpackRejectsRawOutsideRangeAndUndefinedEnums) {
  SpeedCommand m;
  std::uint8_t b[8] = {};
  b[1] = 5 << 4;  // Mode raw 5 at bits 12..14: no enumerator
  EXPECT_EQ(unpack(b, 8, m), Status::out_of_range);
  b[1] = 0x0F;  // E2E_Counter 15 > 14
  EXPECT_EQ(unpack(b, 8, m), Status::out_of_range);
  b[1] = 0;
  // TargetSpeed raw 4095 = 40.95 is the maximum: accepted.
  b[2] = 0xFF;
  b[3] = 0x0F;
  ASSERT_EQ(unpack(b, 8, m), Status::ok);
  EXPECT_NEAR(m.target_speed, 40.95, 1e-9);
  // DesiredAccel raw 8001 (0x1F41) at 28..41 is above 8.000 m/s^2.
  b[3] = static_cast<std::uint8_t>(0x0F | ((0x1F41 & 0xF) << 4));
  b[4] = static_cast<std::uint8_t>((0x1F41 >> 4) & 0xFF);
  b[5] = static_cast<std::uint8_t>((0x1F41 >> 12) & 0x03);
  EXPECT_EQ(unpack(b, 8, m), Status::out_of_range);
  EXPECT_NEAR(m.target_speed, 40.95, 1e-9);  // the failed unpack left the message as it was
}

TEST(DbcRange, UnpackRejectsWrongLengthAndNull) {
  Radar m;
  const std::uint8_t b[8] = {};
  EXPECT_EQ(unpack(b, 7, m), Status::wrong_dlc);
  EXPECT_EQ(unpack(b, 0, m), Status::wrong_dlc);
  EXPECT_EQ(unpack(nullptr, 8, m), Status::null_data);
  double v[16];
  EXPECT_EQ(unpack_physical(0x7FF, b, 8, v, 16), Status::unknown_id);
  EXPECT_EQ(unpack_physical(Radar::kId, b, 8, v, 2), Status::bad_count);
  EXPECT_EQ(pack_physical(Radar::kId, v, 4, nullptr), Status::bad_count);
}

}  // namespace
}  // namespace gw::dbc

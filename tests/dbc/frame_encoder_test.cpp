// FrameEncoder -> FrameDecoder over the per-vehicle channel, and the V2V relay's end-to-end
// protection across two channels.
#include <gtest/gtest.h>

#include <cstdint>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/can_codec/frame_decoder.hpp"
#include "firmware/can_codec/frame_encoder.hpp"
#include "firmware/e2e/e2e_profile.hpp"

namespace gw::fw {
namespace {

TEST(FrameEncoder, StampsCounterAndCrcAndTheHostAcceptsTheSequence) {
  FrameEncoder ecu;
  FrameDecoder host(dbc::Node::host);
  dbc::SpeedCommand cmd;
  cmd.mode = dbc::Mode::cacc;
  for (int i = 0; i < 20; ++i) {
    cmd.target_speed = 0.5 * i;
    hal::CanFrame f;
    ASSERT_EQ(ecu.encode(cmd, f), dbc::Status::ok);
    EXPECT_EQ(f.id, 0x200U);
    EXPECT_EQ(f.len, 8U);
    EXPECT_EQ(e2e_counter_of(f.data), i % 15);
    EXPECT_EQ(f.data[0], e2e_compute_crc(dbc::SpeedCommand::kE2eDataId, f.data, 8));
    double seen = -1;
    const DecodeResult r = host.decode(f, static_cast<std::uint32_t>(10 * i),
                                       [&seen](const auto& m) {
                                         if constexpr (requires { m.target_speed; }) {
                                           seen = m.target_speed;
                                         }
                                       });
    ASSERT_TRUE(r.accepted) << i;
    EXPECT_EQ(r.e2e, i == 0 ? E2eStatus::initial : E2eStatus::ok);
    EXPECT_NEAR(seen, 0.5 * i, 1e-9);
  }
  EXPECT_EQ(host.total_drops(), 0U);
}

TEST(FrameEncoder, RefusedMessageConsumesNoCounter) {
  FrameEncoder enc;
  dbc::VehicleState vs;
  vs.speed = 99.0;  // above 40.95 m/s
  hal::CanFrame f;
  f.id = 0x123;
  EXPECT_EQ(enc.encode(vs, f), dbc::Status::out_of_range);
  EXPECT_EQ(f.id, 0x123U);
  EXPECT_EQ(enc.next_counter(dbc::VehicleState::kIndex), 0U);
  vs.speed = 10.0;
  EXPECT_EQ(enc.encode(vs, f), dbc::Status::ok);
  EXPECT_EQ(enc.next_counter(dbc::VehicleState::kIndex), 1U);
}

TEST(FrameEncoder, NonE2eMessagesAreLeftAsPacked) {
  FrameEncoder enc;
  dbc::SimSync sync;
  sync.tick = 7;
  sync.period_ms = 10;
  hal::CanFrame f;
  ASSERT_EQ(enc.encode(sync, f), dbc::Status::ok);
  EXPECT_EQ(f.data[0], 7U);  // the tick, not a CRC
  EXPECT_EQ(f.data[4], 10U);
}

TEST(FrameEncoder, RelayedBeaconStaysProtectedEndToEnd) {
  FrameEncoder predecessor;
  FrameDecoder successor(dbc::Node::ecu);
  dbc::V2vBeaconTx beacon;
  beacon.role = dbc::Role::leader;
  beacon.input = -1.25;
  beacon.speed = 13.5;
  beacon.position = 512.3;
  beacon.plan_id = 9;
  dbc::V2vBeaconRx got;
  for (int i = 0; i < 3; ++i) {
    hal::CanFrame tx;
    ASSERT_EQ(predecessor.encode(beacon, tx), dbc::Status::ok);
    const DecodeResult r = successor.decode(relay_v2v_beacon(tx), static_cast<std::uint32_t>(100 * i),
                                            [&got](const auto& m) {
                                              if constexpr (std::is_same_v<std::decay_t<decltype(m)>, dbc::V2vBeaconRx>) {
                                                got = m;
                                              }
                                            });
    ASSERT_TRUE(r.accepted);
  }
  EXPECT_EQ(got.role, dbc::Role::leader);
  EXPECT_NEAR(got.input, -1.25, 0.005);
  EXPECT_NEAR(got.speed, 13.5, 0.01);
  EXPECT_NEAR(got.position, 512.3, 0.05);
  EXPECT_EQ(got.plan_id, 9U);
  // A relay that altered a byte would be caught by the successor.
  hal::CanFrame tx;
  ASSERT_EQ(predecessor.encode(beacon, tx), dbc::Status::ok);
  hal::CanFrame rx = relay_v2v_beacon(tx);
  rx.data[7] ^= 0x01;
  EXPECT_EQ(successor.decode(rx, 300).reason, DropReason::bad_crc);
}

}  // namespace
}  // namespace gw::fw

namespace gw::fw {
namespace {

TEST(FrameEncoder, SpatLightFamilyByIndex) {
  FrameEncoder host;
  FrameDecoder ecu(dbc::Node::ecu);
  dbc::SpatLight0 spat;
  spat.phase = dbc::Phase::red;
  spat.time_to_change = 41.2;
  spat.stop_line_position = 2000;
  spat.green_duration = 75.0;
  spat.red_duration = 95.0;
  hal::CanFrame f;
  ASSERT_EQ(host.encode_spat_light(3, spat, f), dbc::Status::ok);
  EXPECT_EQ(f.id, 0x403U);
  EXPECT_EQ(f.data[0], e2e_compute_crc(dbc::SpatLight3::kE2eDataId, f.data, 8));
  EXPECT_EQ(host.encode_spat_light(8, spat, f), dbc::Status::unknown_id);
  int light = -1;
  dbc::SpatLight0 got;
  ASSERT_TRUE(ecu.decode(f, 0, [&](const auto& m) {
                   using T = std::decay_t<decltype(m)>;
                   if constexpr (dbc::SpatLightFamily<T>::kMember) {
                     light = static_cast<int>(dbc::SpatLightFamily<T>::kNumber);
                     got = dbc::to_spat_light0(m);
                   }
                 }).accepted);
  EXPECT_EQ(light, 3);
  EXPECT_EQ(dbc::spat_light_number(f.id), 3);
  EXPECT_EQ(got.phase, dbc::Phase::red);
  EXPECT_NEAR(got.time_to_change, 41.2, 1e-9);
  EXPECT_EQ(got.stop_line_position, 2000U);
  EXPECT_NEAR(got.red_duration, 95.0, 1e-9);
}

}  // namespace
}  // namespace gw::fw

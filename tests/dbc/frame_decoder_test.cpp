// FrameDecoder: each drop reason on a hand-built frame, the typed hand-over, and timeouts.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/can_codec/frame_decoder.hpp"
#include "firmware/e2e/e2e_profile.hpp"
#include "hal/can_status.hpp"

namespace gw::fw {
namespace {

template <class Msg>
hal::CanFrame protected_frame(const Msg& m, std::uint8_t counter) {
  hal::CanFrame f;
  f.id = Msg::kId;
  f.len = Msg::kDlc;
  EXPECT_EQ(dbc::pack(m, f.data), dbc::Status::ok);
  if constexpr (Msg::kHasE2e) {
    EXPECT_TRUE(e2e_protect(Msg::kE2eDataId, counter, f.data, f.len));
  }
  return f;
}

struct Capture {
  int vehicle_state = 0;
  int other = 0;
  double speed = -1;
  void operator()(const dbc::VehicleState& m) {
    ++vehicle_state;
    speed = m.speed;
  }
  template <class T>
  void operator()(const T&) {
    ++other;
  }
};

TEST(FrameDecoder, AcceptsAndHandsOverTheTypedMessage) {
  FrameDecoder dec(dbc::Node::ecu);
  Capture cap;
  dbc::VehicleState vs;
  vs.speed = 13.89;
  const DecodeResult r = dec.decode(protected_frame(vs, 0), 0, cap);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.e2e, E2eStatus::initial);
  EXPECT_EQ(r.message_index, static_cast<int>(dbc::VehicleState::kIndex));
  EXPECT_EQ(cap.vehicle_state, 1);
  EXPECT_NEAR(cap.speed, 13.89, 1e-9);
  EXPECT_TRUE(dec.decode(protected_frame(vs, 1), 10, cap).accepted);
  EXPECT_EQ(dec.accepted(), 2U);
  EXPECT_EQ(dec.total_drops(), 0U);
}

TEST(FrameDecoder, EveryDropReasonIsCountedAndNothingIsHandedOver) {
  FrameDecoder dec(dbc::Node::ecu);
  Capture cap;
  dbc::VehicleState vs;
  ASSERT_TRUE(dec.decode(protected_frame(vs, 3), 0, cap).accepted);

  hal::CanFrame repeated = protected_frame(vs, 3);
  EXPECT_EQ(dec.decode(repeated, 10, cap).reason, DropReason::bad_sequence);

  hal::CanFrame corrupt = protected_frame(vs, 4);
  corrupt.data[6] ^= 0x80;
  EXPECT_EQ(dec.decode(corrupt, 10, cap).reason, DropReason::bad_crc);

  hal::CanFrame short_frame = protected_frame(vs, 4);
  short_frame.len = 7;
  EXPECT_EQ(dec.decode(short_frame, 10, cap).reason, DropReason::wrong_dlc);

  hal::CanFrame ext = protected_frame(vs, 4);
  ext.extended = true;
  EXPECT_EQ(dec.decode(ext, 10, cap).reason, DropReason::bad_format);

  hal::CanFrame unknown;
  unknown.id = 0x7FF;
  unknown.len = 8;
  EXPECT_EQ(dec.decode(unknown, 10, cap).reason, DropReason::unknown_id);

  dbc::SpeedCommand cmd;  // sent by the ECU, received by the host only
  EXPECT_EQ(dec.decode(protected_frame(cmd, 0), 10, cap).reason, DropReason::not_receiver);

  // Accel raw -1024 = -10.24 m/s^2 < -10: a valid CRC around an out-of-range value.
  hal::CanFrame wild = protected_frame(vs, 4);
  wild.data[3] = static_cast<std::uint8_t>(wild.data[3] & 0x0F);  // accel bits 28..31 = 0
  wild.data[4] = 0x40;                                             // bits 32..38 = 0b1000000 -> raw 0x400
  ASSERT_TRUE(e2e_protect(dbc::VehicleState::kE2eDataId, 4, wild.data, 8));
  EXPECT_EQ(dec.decode(wild, 10, cap).reason, DropReason::out_of_range);

  EXPECT_EQ(cap.vehicle_state, 1);  // only the first frame reached the handler
  EXPECT_EQ(cap.other, 0);
  for (auto reason : {DropReason::bad_sequence, DropReason::bad_crc, DropReason::wrong_dlc, DropReason::bad_format,
                      DropReason::unknown_id, DropReason::not_receiver, DropReason::out_of_range}) {
    EXPECT_EQ(dec.drops(reason), 1U) << to_string(reason);
  }
  EXPECT_EQ(dec.total_drops(), 7U);
  EXPECT_EQ(dec.accepted(), 1U);
  EXPECT_EQ(dec.e2e_error_total(), 2U);  // one REPEATED, one WRONGCRC
}

TEST(FrameDecoder, IsoTpFramesPassRawWithAnyClassicLength) {
  FrameDecoder dec(dbc::Node::ecu);
  Capture cap;
  hal::CanFrame sf;
  sf.id = dbc::IsoTpPlanRx::kId;
  sf.len = 3;  // unpadded single frame: PCI 0x02 + 2 bytes
  sf.data[0] = 0x02;
  const DecodeResult r = dec.decode(sf, 0, cap);
  EXPECT_TRUE(r.accepted);
  EXPECT_TRUE(r.iso_tp);
  EXPECT_EQ(cap.other, 0);
  sf.len = 0;
  EXPECT_EQ(dec.decode(sf, 0, cap).reason, DropReason::wrong_dlc);
  sf.id = dbc::IsoTpPlanTx::kId;  // the ECU's own transmit ID
  sf.len = 8;
  EXPECT_EQ(dec.decode(sf, 0, cap).reason, DropReason::not_receiver);
}

// The plan-transfer messages are CAN FD in the DBC (VFrameFormat StandardCAN_FD, DLC 64): CAN
// FD frames up to 64 bytes and classic ones (a classic-CAN scenario) pass; elsewhere a CAN FD
// frame is a format error.
TEST(FrameDecoder, CanFdFramesOnlyWhereTheDbcDeclaresThem) {
  static_assert(dbc::IsoTpPlanRx::kIsFd && dbc::IsoTpPlanRx::kDlc == 64);
  static_assert(dbc::IsoTpPlanRxFc::kIsFd && dbc::IsoTpPlanRxFc::kDlc == 8);
  static_assert(!dbc::VehicleState::kIsFd);
  FrameDecoder dec(dbc::Node::ecu);
  Capture cap;
  hal::CanFrame cf;
  cf.id = dbc::IsoTpPlanRx::kId;
  cf.fd = true;
  cf.fd_flags = hal::kCanFdBrs;
  cf.len = 64;
  cf.data[0] = 0x21;
  EXPECT_TRUE(dec.decode(cf, 0, cap).accepted);
  cf.len = 12;  // an escape SF or a last CF
  EXPECT_TRUE(dec.decode(cf, 0, cap).accepted);
  cf.fd = false;
  cf.fd_flags = 0;
  cf.len = 8;
  EXPECT_TRUE(dec.decode(cf, 0, cap).accepted);
  hal::CanFrame fc;  // our own FC ID is ECU-sent: not received; the host's FC for 0x602 is
  fc.id = dbc::IsoTpPlanTxFc::kId;
  fc.fd = true;
  fc.len = 8;
  fc.data[0] = 0x30;
  EXPECT_TRUE(dec.decode(fc, 0, cap).accepted);
  fc.len = 12;  // beyond the FC message's DLC 8
  EXPECT_EQ(dec.decode(fc, 0, cap).reason, DropReason::wrong_dlc);
  dbc::VehicleState vs;
  hal::CanFrame fd_state = protected_frame(vs, 0);
  fd_state.fd = true;
  EXPECT_EQ(dec.decode(fd_state, 0, cap).reason, DropReason::bad_format);
  EXPECT_EQ(cap.vehicle_state, 0);
}

TEST(FrameDecoder, TimeoutsFollowEachMessageCycle) {
  FrameDecoder dec(dbc::Node::ecu, 0);
  // The ECU receives 11 protected messages: VehicleState and Radar (10 ms x 5 = 50 ms
  // timeout), V2vBeaconRx and SpatLight0..7 (100 ms x 5 = 500 ms).
  EXPECT_EQ(dec.poll_timeouts(49), 0U);
  EXPECT_EQ(dec.poll_timeouts(50), 2U);
  EXPECT_EQ(dec.poll_timeouts(499), 2U);
  EXPECT_EQ(dec.poll_timeouts(500), 11U);
  EXPECT_EQ(dec.e2e(dbc::VehicleState::kIndex).count(E2eStatus::no_data), 1U);
  dbc::VehicleState vs;
  EXPECT_EQ(dec.decode(protected_frame(vs, 9), 510).e2e, E2eStatus::initial);
  EXPECT_EQ(dec.poll_timeouts(520), 10U);
  FrameDecoder host(dbc::Node::host, 0);
  EXPECT_EQ(host.poll_timeouts(50), 1U);  // the host supervises SpeedCommand
  EXPECT_EQ(host.poll_timeouts(500), 2U);  // and V2vBeaconTx
}

TEST(FrameDecoder, FitsItsBudget) {
  EXPECT_LE(sizeof(FrameDecoder), kFrameDecoderBudgetBytes);
  std::printf("sizeof(FrameDecoder) = %zu bytes, sizeof(E2eReceiver) = %zu bytes\n", sizeof(FrameDecoder),
              sizeof(E2eReceiver));
}

}  // namespace
}  // namespace gw::fw

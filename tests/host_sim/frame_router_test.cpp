// FrameRouter: plan ISO-TP frames predecessor → successor and their flow control back, the
// platoon-aware leader's PlatoonRound / PlatoonReport, and the host's flow control for the
// last vehicle's plan (plan_flow_control), as the bytes ISO 15765-2:2016 §9.6.5 prescribes.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "can_dbc/greenwave_dbc.hpp"
#include "hal/can_status.hpp"
#include "sim_host/host_sim/frame_router.hpp"
#include "sim_host/host_sim/plan_flow_control.hpp"

namespace gw::sim {
namespace {

hal::CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  hal::CanFrame f;
  f.id = id;
  for (const auto b : bytes) f.data[f.len++] = b;
  return f;
}

std::vector<std::uint8_t> bytes(const hal::CanFrame& f) { return {f.data, f.data + f.len}; }

// A First Frame of a 200-byte plan (FF_DL 0x0C8), classic CAN, padded to 8.
hal::CanFrame first_frame() { return frame(dbc::IsoTpPlanTx::kId, {0x10, 0xC8, 1, 2, 3, 4, 5, 6}); }

// ISO 15765-2:2016 §9.6.5 FC: FS = 0 (CTS), BS = 0, STmin = 0, then the pad byte to CAN_DL 8.
const std::vector<std::uint8_t> kFcCtsBs0StMin0Padded = {0x30, 0x00, 0x00, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC};

TEST(FrameRouter, PlanOfVehicleTwoGoesToVehicleThreeAsIsoTpPlanRx) {
  FrameRouter r(4, 8);
  const hal::CanFrame cf = frame(dbc::IsoTpPlanTx::kId, {0x21, 9, 8, 7, 6, 5, 4, 3});
  r.route(1, cf, true);  // vehicle 2 (channel index 1)
  ASSERT_EQ(r.due(2).size(), 1U);
  EXPECT_EQ(r.due(2)[0].id, dbc::IsoTpPlanRx::kId);
  EXPECT_EQ(bytes(r.due(2)[0]), bytes(cf));  // bytes unchanged
  EXPECT_TRUE(r.due(0).empty());
  EXPECT_TRUE(r.due(1).empty());
  EXPECT_TRUE(r.due(3).empty());
  EXPECT_EQ(r.isotp_relayed(), 1U);
}

TEST(FrameRouter, SuccessorFlowControlGoesBackToThePredecessorAsIsoTpPlanTxFc) {
  FrameRouter r(3, 8);
  const hal::CanFrame fc = frame(dbc::IsoTpPlanRxFc::kId, {0x30, 0x00, 0x02, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC});
  r.route(2, fc, true);
  ASSERT_EQ(r.due(1).size(), 1U);
  EXPECT_EQ(r.due(1)[0].id, dbc::IsoTpPlanTxFc::kId);
  EXPECT_EQ(bytes(r.due(1)[0]), bytes(fc));
  EXPECT_EQ(r.isotp_relayed(), 1U);
  r.route(0, fc, true);  // the first vehicle has no predecessor
  EXPECT_TRUE(r.due(0).empty());
  EXPECT_EQ(r.isotp_relayed(), 1U);
}

TEST(FrameRouter, FramesKeepTheirOrderAndClearEmptiesOneChannel) {
  FrameRouter r(2, 8);
  r.route(0, first_frame(), true);
  r.route(0, frame(dbc::PlatoonRoundTx::kId, {1, 2, 3, 4, 5, 6, 7, 8}), false);
  r.route(0, frame(dbc::IsoTpPlanTx::kId, {0x21, 1, 1, 1, 1, 1, 1, 1}), true);
  ASSERT_EQ(r.due(1).size(), 3U);
  EXPECT_EQ(r.due(1)[0].data[0], 0x10);
  EXPECT_EQ(r.due(1)[1].id, dbc::PlatoonRoundRx::kId);
  EXPECT_EQ(r.due(1)[2].data[0], 0x21);
  r.clear(1);
  EXPECT_TRUE(r.due(1).empty());
}

TEST(FrameRouter, LastVehicleFirstFrameIsAnsweredWithFcCtsBs0StMin0) {
  FrameRouter r(3, 8);
  r.route(2, first_frame(), true);
  ASSERT_EQ(r.due(2).size(), 1U);  // back on the last vehicle's own channel
  const hal::CanFrame& fc = r.due(2)[0];
  EXPECT_EQ(fc.id, dbc::IsoTpPlanTxFc::kId);
  EXPECT_FALSE(fc.extended);
  EXPECT_FALSE(fc.fd);
  EXPECT_EQ(fc.fd_flags, 0);
  EXPECT_EQ(bytes(fc), kFcCtsBs0StMin0Padded);
  EXPECT_EQ(r.isotp_relayed(), 0U);  // the host's own FC is not a relayed frame
  // Its consecutive frames need no answer (BS 0: no further FC).
  r.clear(2);
  r.route(2, frame(dbc::IsoTpPlanTx::kId, {0x21, 1, 2, 3, 4, 5, 6, 7}), true);
  EXPECT_TRUE(r.due(2).empty());
  EXPECT_TRUE(r.due(1).empty());
}

TEST(FrameRouter, FramesTheDecoderDidNotTakeAsIsoTpAreNotRelayedAsPlan) {
  FrameRouter r(3, 8);
  r.route(0, first_frame(), false);
  r.route(2, first_frame(), false);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(r.due(k).empty());
}

TEST(FrameRouter, PlatoonRoundGoesOnPlatoonReportGoesBack) {
  FrameRouter r(3, 8);
  const hal::CanFrame round = frame(dbc::PlatoonRoundTx::kId, {1, 2, 3, 4, 5, 6, 7, 8});
  const hal::CanFrame report = frame(dbc::PlatoonReportTx::kId, {8, 7, 6, 5, 4, 3, 2, 1});
  r.route(0, round, false);
  r.route(2, report, false);
  ASSERT_EQ(r.due(1).size(), 2U);
  EXPECT_EQ(r.due(1)[0].id, dbc::PlatoonRoundRx::kId);
  EXPECT_EQ(bytes(r.due(1)[0]), bytes(round));
  EXPECT_EQ(r.due(1)[1].id, dbc::PlatoonReportRx::kId);
  EXPECT_EQ(bytes(r.due(1)[1]), bytes(report));
  r.route(2, round, false);   // the last vehicle has no successor
  r.route(0, report, false);  // the first no predecessor
  EXPECT_TRUE(r.due(0).empty());
  EXPECT_TRUE(r.due(2).empty());
  EXPECT_EQ(r.isotp_relayed(), 0U);
}

TEST(FrameRouter, OtherFramesGoNowhere) {
  FrameRouter r(3, 8);
  r.route(1, frame(dbc::SpeedCommand::kId, {0, 0, 0, 0, 0, 0, 0, 0}), false);
  r.route(1, frame(dbc::IsoTpPlanRx::kId, {0x10, 0xC8, 0, 0, 0, 0, 0, 0}), true);  // not the ECU's to send
  for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(r.due(k).empty());
}

TEST(PlanFlowControl, CanFdFirstFrameGetsTheFcInItsFrameFormat) {
  hal::CanFrame ff;
  ff.id = dbc::IsoTpPlanTx::kId;
  ff.fd = true;
  ff.fd_flags = hal::kCanFdBrs;
  ff.len = 64;
  ff.data[0] = 0x10;
  ff.data[1] = 0xC8;
  ASSERT_TRUE(is_first_frame(ff));
  const hal::CanFrame fc = plan_flow_control(ff);
  EXPECT_EQ(fc.id, dbc::IsoTpPlanTxFc::kId);
  EXPECT_TRUE(fc.fd);
  EXPECT_EQ(fc.fd_flags, hal::kCanFdBrs);
  EXPECT_EQ(bytes(fc), kFcCtsBs0StMin0Padded);  // CAN_DL 8: 3 PCI bytes, padded
}

TEST(PlanFlowControl, OnlyFirstFramesAreFirstFrames) {
  EXPECT_TRUE(is_first_frame(frame(dbc::IsoTpPlanTx::kId, {0x1F, 0xFF})));
  EXPECT_FALSE(is_first_frame(frame(dbc::IsoTpPlanTx::kId, {0x07, 1, 2, 3, 4, 5, 6, 7})));  // SF
  EXPECT_FALSE(is_first_frame(frame(dbc::IsoTpPlanTx::kId, {0x21, 1})));                     // CF
  EXPECT_FALSE(is_first_frame(frame(dbc::IsoTpPlanTx::kId, {0x30, 0, 0})));                  // FC
  EXPECT_FALSE(is_first_frame(frame(dbc::IsoTpPlanTx::kId, {})));                           // empty
}

}  // namespace
}  // namespace gw::sim

// Sender byte sequences, pacing and timeouts (ISO 15765-2:2016 §9.6, §9.8).
#include <gtest/gtest.h>

#include "firmware/isotp/isotp_sender.hpp"
#include "recording_port.hpp"

namespace gw::fw::isotp {
namespace {

using test::frame;
using test::hex;

struct SenderFixture : ::testing::Test {
  SenderFixture() {
    cfg.tx_id = 0x7E0;
    cfg.rx_id = 0x7E8;
    for (int i = 0; i < 64; ++i) msg[i] = static_cast<std::uint8_t>(i);
  }
  Config cfg;
  test::RecordingPort port;
  std::uint8_t msg[64];
};

TEST_F(SenderFixture, SingleFrameUnpaddedAndPadded) {
  Sender s(cfg, port);
  ASSERT_TRUE(s.start(msg + 1, 3, 0));
  ASSERT_EQ(port.sent.size(), 1U);
  EXPECT_EQ(hex(port.sent[0]), "03 01 02 03");  // SF_DL 3, CAN_DL 4 (no padding)
  EXPECT_EQ(port.sent[0].id, 0x7E0U);
  EXPECT_EQ(s.result(), Result::ok);
  cfg.padding = true;
  cfg.pad_byte = 0xAA;
  ASSERT_TRUE(s.start(msg + 0x11, 2, 0));
  EXPECT_EQ(hex(port.sent[1]), "02 11 12 AA AA AA AA AA");
}

TEST_F(SenderFixture, FirstFrameThenConsecutiveAfterCts) {
  // 17 bytes: FF carries 6 (00..05), CF1 7 (06..0C), CF2 the last 4 (0D..10).
  Sender s(cfg, port);
  ASSERT_TRUE(s.start(msg, 17, 0));
  ASSERT_EQ(port.sent.size(), 1U);
  EXPECT_EQ(hex(port.sent[0]), "10 11 00 01 02 03 04 05");
  s.poll(500);
  EXPECT_EQ(port.sent.size(), 1U);  // waiting for FC
  s.on_flow_control(frame(0x7E8, {0x30, 0x00, 0x00}), 1000);
  ASSERT_EQ(port.sent.size(), 3U);
  EXPECT_EQ(hex(port.sent[1]), "21 06 07 08 09 0A 0B 0C");
  EXPECT_EQ(hex(port.sent[2]), "22 0D 0E 0F 10");
  EXPECT_EQ(s.result(), Result::ok);
  EXPECT_FALSE(s.busy());
}

TEST_F(SenderFixture, PaddedLastConsecutiveFrame) {
  cfg.padding = true;
  Sender s(cfg, port);
  ASSERT_TRUE(s.start(msg, 17, 0));
  s.on_flow_control(frame(0x7E8, {0x30, 0x00, 0x00, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC}), 0);
  ASSERT_EQ(port.sent.size(), 3U);
  EXPECT_EQ(hex(port.sent[2]), "22 0D 0E 0F 10 CC CC CC");
}

TEST_F(SenderFixture, SequenceNumberWrapsAfter15) {
  // 118 = 6 + 16·7 bytes: CFs 21..2F (15 frames), then 20 (SN wraps to 0).
  cfg.max_frames_per_poll = 100;
  Sender s(cfg, port);
  static std::uint8_t big[118];
  ASSERT_TRUE(s.start(big, 118, 0));
  s.on_flow_control(frame(0x7E8, {0x30, 0, 0}), 0);
  ASSERT_EQ(port.sent.size(), 17U);
  EXPECT_EQ(port.sent[1].data[0], 0x21);
  EXPECT_EQ(port.sent[15].data[0], 0x2F);
  EXPECT_EQ(port.sent[16].data[0], 0x20);
  EXPECT_EQ(s.result(), Result::ok);
}

TEST_F(SenderFixture, BlockSizeWaitsForNextFlowControl) {
  Sender s(cfg, port);
  ASSERT_TRUE(s.start(msg, 40, 0));  // 6 + 5 CFs (7,7,7,7,6)
  s.on_flow_control(frame(0x7E8, {0x30, 0x02, 0x00}), 0);
  EXPECT_EQ(port.sent.size(), 3U);  // FF + BS=2 CFs
  s.poll(10);
  EXPECT_EQ(port.sent.size(), 3U);
  s.on_flow_control(frame(0x7E8, {0x30, 0x02, 0x00}), 20);
  EXPECT_EQ(port.sent.size(), 5U);
  s.on_flow_control(frame(0x7E8, {0x30, 0x02, 0x00}), 30);
  EXPECT_EQ(port.sent.size(), 6U);
  EXPECT_EQ(hex(port.sent[5]), "25 22 23 24 25 26 27");
  EXPECT_EQ(s.result(), Result::ok);
}

TEST_F(SenderFixture, StMinMillisecondsAndMicroseconds) {
  Sender s(cfg, port);
  ASSERT_TRUE(s.start(msg, 27, 0));  // FF + 3 CFs
  s.on_flow_control(frame(0x7E8, {0x30, 0x00, 0x05}), 1000);  // STmin 5 ms
  EXPECT_EQ(port.sent.size(), 2U);   // first CF right after the FC
  s.poll(5999);
  EXPECT_EQ(port.sent.size(), 2U);
  s.poll(6000);
  EXPECT_EQ(port.sent.size(), 3U);
  s.poll(11000);  // CF3, 5 ms after CF2
  EXPECT_EQ(port.sent.size(), 4U);
  EXPECT_EQ(s.result(), Result::ok);
  ASSERT_TRUE(s.start(msg, 27, 20000));
  s.on_flow_control(frame(0x7E8, {0x30, 0x00, 0xF3}), 20000);  // STmin 300 µs
  const auto base = port.sent.size();
  s.poll(20299);
  EXPECT_EQ(port.sent.size(), base);
  s.poll(20300);
  EXPECT_EQ(port.sent.size(), base + 1);
}

TEST_F(SenderFixture, WaitRestartsNbsAndTooManyWaitsAbort) {
  cfg.wft_max = 2;
  Sender s(cfg, port);
  ASSERT_TRUE(s.start(msg, 20, 0));
  s.on_flow_control(frame(0x7E8, {0x31, 0, 0}), 900'000);
  s.poll(1'500'000);  // N_Bs restarted at 0.9 s, so not expired yet
  EXPECT_TRUE(s.busy());
  s.on_flow_control(frame(0x7E8, {0x31, 0, 0}), 1'600'000);
  s.on_flow_control(frame(0x7E8, {0x31, 0, 0}), 1'700'000);  // third WAIT > wft_max 2
  EXPECT_EQ(s.result(), Result::wft_overrun);
}

TEST_F(SenderFixture, OverflowInvalidFsAndTimeouts) {
  Sender s(cfg, port);
  ASSERT_TRUE(s.start(msg, 20, 0));
  s.on_flow_control(frame(0x7E8, {0x32, 0, 0}), 0);
  EXPECT_EQ(s.result(), Result::buffer_overflow);
  ASSERT_TRUE(s.start(msg, 20, 0));
  s.on_flow_control(frame(0x7E8, {0x35, 0, 0}), 0);
  EXPECT_EQ(s.result(), Result::invalid_fs);
  ASSERT_TRUE(s.start(msg, 20, 0));
  s.on_flow_control(frame(0x7E8, {0x30, 0}), 0);  // FC shorter than 3 bytes: ignored
  s.poll(999'999);
  EXPECT_TRUE(s.busy());
  s.poll(1'000'000);  // N_Bs = 1000 ms after the FF
  EXPECT_EQ(s.result(), Result::timeout_bs);
  port.refuse = true;
  ASSERT_TRUE(s.start(msg, 3, 0));
  s.poll(999'999);
  EXPECT_TRUE(s.busy());
  s.poll(1'000'000);  // N_As = 1000 ms
  EXPECT_EQ(s.result(), Result::timeout_a);
  EXPECT_EQ(std::string(to_string(s.result())), "N_TIMEOUT_A");
}

TEST_F(SenderFixture, BoundedFramesPerPoll) {
  cfg.max_frames_per_poll = 4;
  Sender s(cfg, port);
  static std::uint8_t big[200];
  ASSERT_TRUE(s.start(big, 200, 0));  // 6 + 28 CFs (27·7 = 189, + 5)
  s.on_flow_control(frame(0x7E8, {0x30, 0, 0}), 0);
  EXPECT_EQ(port.sent.size(), 1U + 4U);
  s.poll(1);
  EXPECT_EQ(port.sent.size(), 1U + 8U);
  for (int i = 0; i < 10; ++i) s.poll(2);
  EXPECT_EQ(port.sent.size(), 1U + 28U);
  EXPECT_EQ(s.bytes_sent(), 200U);
}

}  // namespace
}  // namespace gw::fw::isotp

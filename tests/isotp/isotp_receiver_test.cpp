// Receiver: FC bytes it answers with, reassembly, and every abort path.
#include <gtest/gtest.h>

#include "firmware/isotp/isotp_channel.hpp"
#include "recording_port.hpp"

namespace gw::fw::isotp {
namespace {

using test::frame;
using test::hex;

struct ReceiverFixture : ::testing::Test {
  ReceiverFixture() {
    cfg.tx_id = 0x7E8;
    cfg.rx_id = 0x7E0;
    cfg.block_size = 2;
    cfg.st_min_raw = 0xF5;  // ask for 500 µs
  }
  Config cfg;
  test::RecordingPort port;
  std::uint8_t buf[64] = {};
};

TEST_F(ReceiverFixture, SingleFrame) {
  Receiver r(cfg, port, buf, sizeof buf);
  r.on_frame(frame(0x7E0, {0x03, 0xAA, 0xBB, 0xCC, 0x55, 0x55, 0x55, 0x55}), 0);  // padded
  ASSERT_TRUE(r.has_message());
  EXPECT_EQ(r.size(), 3U);
  EXPECT_EQ(r.data()[2], 0xCC);
  EXPECT_TRUE(port.sent.empty());  // no FC for an SF
  r.release(0);
  EXPECT_FALSE(r.has_message());
}

TEST_F(ReceiverFixture, MultiFrameWithBlockSize) {
  Receiver r(cfg, port, buf, sizeof buf);
  r.on_frame(frame(0x7E0, {0x10, 0x1B, 1, 2, 3, 4, 5, 6}), 0);  // FF_DL 27
  ASSERT_EQ(port.sent.size(), 1U);
  EXPECT_EQ(hex(port.sent[0]), "30 02 F5");  // CTS, BS 2, STmin 0xF5
  EXPECT_EQ(port.sent[0].id, 0x7E8U);
  r.on_frame(frame(0x7E0, {0x21, 7, 8, 9, 10, 11, 12, 13}), 100);
  EXPECT_EQ(port.sent.size(), 1U);
  r.on_frame(frame(0x7E0, {0x22, 14, 15, 16, 17, 18, 19, 20}), 200);
  ASSERT_EQ(port.sent.size(), 2U);  // block of 2 done (6 + 14 = 20 of 27): next CTS
  EXPECT_EQ(hex(port.sent[1]), "30 02 F5");
  EXPECT_FALSE(r.has_message());
  r.on_frame(frame(0x7E0, {0x23, 21, 22, 23, 24, 25, 26, 27}), 300);
  ASSERT_TRUE(r.has_message());
  EXPECT_EQ(port.sent.size(), 2U);  // no FC after the last CF
  EXPECT_EQ(r.size(), 27U);
  for (std::uint8_t i = 0; i < 27; ++i) EXPECT_EQ(r.data()[i], i + 1) << int(i);
}

TEST_F(ReceiverFixture, PaddedFcAndEscapeFirstFrame) {
  cfg.padding = true;
  cfg.block_size = 0;
  cfg.st_min_raw = 0;
  static std::uint8_t big[30000];
  Receiver r(cfg, port, big, sizeof big);
  r.on_frame(frame(0x7E0, {0x10, 0x00, 0x00, 0x00, 0x61, 0xA8, 0xDE, 0xAD}), 0);  // FF_DL 25000
  ASSERT_TRUE(r.receiving());
  EXPECT_EQ(hex(port.sent[0]), "30 00 00 CC CC CC CC CC");
  EXPECT_EQ(r.bytes_received(), 2U);
}

TEST_F(ReceiverFixture, WrongSequenceNumberAborts) {
  Receiver r(cfg, port, buf, sizeof buf);
  r.on_frame(frame(0x7E0, {0x10, 0x14, 1, 2, 3, 4, 5, 6}), 0);
  r.on_frame(frame(0x7E0, {0x22, 7, 8, 9, 10, 11, 12, 13}), 10);  // expected SN 1
  EXPECT_FALSE(r.receiving());
  EXPECT_EQ(r.last_result(), Result::wrong_sn);
  EXPECT_EQ(r.stats().wrong_sn, 1U);
  r.on_frame(frame(0x7E0, {0x21, 7, 8, 9, 10, 11, 12, 13}), 20);  // no reception any more
  EXPECT_FALSE(r.has_message());
}

TEST_F(ReceiverFixture, ConsecutiveFrameTimeoutNcr) {
  Receiver r(cfg, port, buf, sizeof buf);
  r.on_frame(frame(0x7E0, {0x10, 0x14, 1, 2, 3, 4, 5, 6}), 0);
  r.on_frame(frame(0x7E0, {0x21, 7, 8, 9, 10, 11, 12, 13}), 400'000);
  r.poll(1'399'999);  // N_Cr (1000 ms) counts from the last CF
  EXPECT_TRUE(r.receiving());
  r.poll(1'400'000);
  EXPECT_EQ(r.last_result(), Result::timeout_cr);
  EXPECT_EQ(r.stats().timeouts_cr, 1U);
}

TEST_F(ReceiverFixture, TooLongMessageGetsOverflow) {
  Receiver r(cfg, port, buf, sizeof buf);
  r.on_frame(frame(0x7E0, {0x10, 0x41, 1, 2, 3, 4, 5, 6}), 0);  // FF_DL 65 > 64
  ASSERT_EQ(port.sent.size(), 1U);
  EXPECT_EQ(hex(port.sent[0]), "32 02 F5");  // FS = OVFLW
  EXPECT_EQ(r.last_result(), Result::buffer_overflow);
  EXPECT_FALSE(r.receiving());
}

TEST_F(ReceiverFixture, MalformedFramesAreCountedAndIgnored) {
  Receiver r(cfg, port, buf, sizeof buf);
  r.on_frame(frame(0x7E0, {0x00, 1, 2}), 0);                      // SF_DL 0 (FD escape) on classic
  r.on_frame(frame(0x7E0, {0x05, 1, 2}), 0);                      // SF_DL 5 but 2 data bytes
  r.on_frame(frame(0x7E0, {0x08, 1, 2, 3, 4, 5, 6, 7}), 0);       // SF_DL 8 > 7
  r.on_frame(frame(0x7E0, {0x10, 0x14, 1, 2, 3, 4, 5}), 0);       // FF with CAN_DL 7
  r.on_frame(frame(0x7E0, {0x10, 0x05, 1, 2, 3, 4, 5, 6}), 0);    // FF_DL 5 fits an SF
  r.on_frame(frame(0x7E0, {0x45}), 0);                            // PCI type 4
  r.on_frame(hal::CanFrame{}, 0);                                 // empty
  EXPECT_EQ(r.stats().malformed, 7U);
  EXPECT_FALSE(r.has_message());
  EXPECT_TRUE(port.sent.empty());
  r.on_frame(frame(0x7E0, {0x10, 0x14, 1, 2, 3, 4, 5, 6}), 0);
  r.on_frame(frame(0x7E0, {0x21, 7, 8}), 0);                      // CF with 2 of the 7 owed
  EXPECT_EQ(r.stats().malformed, 8U);
  EXPECT_TRUE(r.receiving());
}

TEST_F(ReceiverFixture, NewFirstFrameInterruptsReception) {
  Receiver r(cfg, port, buf, sizeof buf);
  r.on_frame(frame(0x7E0, {0x10, 0x14, 1, 2, 3, 4, 5, 6}), 0);
  r.on_frame(frame(0x7E0, {0x10, 0x09, 9, 9, 9, 9, 9, 9}), 10);  // §9.8.3: restart
  EXPECT_EQ(r.stats().unexpected_pdu, 1U);
  r.on_frame(frame(0x7E0, {0x21, 8, 7, 0x55, 0x55}), 20);          // 3 bytes owed; padded
  ASSERT_TRUE(r.has_message());
  EXPECT_EQ(r.size(), 9U);
  EXPECT_EQ(r.data()[7], 7);
}

TEST_F(ReceiverFixture, BusyBufferHoldsTheSenderOffWithWait) {
  cfg.wait_interval_us = 100'000;
  cfg.wft_max = 3;
  Receiver r(cfg, port, buf, sizeof buf);
  r.on_frame(frame(0x7E0, {0x02, 1, 2}), 0);
  ASSERT_TRUE(r.has_message());
  r.on_frame(frame(0x7E0, {0x10, 0x0A, 1, 2, 3, 4, 5, 6}), 10);  // unreleased: WAIT
  ASSERT_EQ(port.sent.size(), 1U);
  EXPECT_EQ(hex(port.sent[0]), "31 02 F5");
  r.poll(100'010);
  ASSERT_EQ(port.sent.size(), 2U);  // second WAIT after wait_interval
  EXPECT_EQ(port.sent[1].data[0], 0x31);
  r.release(150'000);               // buffer free: the held FF is answered with CTS
  ASSERT_EQ(port.sent.size(), 3U);
  EXPECT_EQ(port.sent[2].data[0], 0x30);
  r.on_frame(frame(0x7E0, {0x21, 7, 8, 9, 10}), 160'000);
  ASSERT_TRUE(r.has_message());
  EXPECT_EQ(r.size(), 10U);
  EXPECT_EQ(r.data()[9], 10);
}

TEST(IsoTpBudget, ReportSizes) {
  std::printf("sizeof Sender=%zu Receiver=%zu Channel=%zu Endpoint<32768>=%zu\n", sizeof(Sender),
              sizeof(Receiver), sizeof(Channel), sizeof(Endpoint<kPlanRxCapacity>));
  EXPECT_LE(sizeof(Channel), kChannelStateBudget);
}

}  // namespace
}  // namespace gw::fw::isotp

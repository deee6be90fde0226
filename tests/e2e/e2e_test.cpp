// E2E protection: CRC-8 SAE J1850 parameter sets, protect(), and every receiver outcome of
// the AUTOSAR E2E profile 1 style check.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "firmware/e2e/crc8_sae_j1850.hpp"
#include "firmware/e2e/e2e_profile.hpp"
#include "firmware/e2e/e2e_receiver.hpp"

namespace gw::fw {
namespace {

const std::uint8_t kCheck[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};

// Independent bit-serial CRC (no table) to check the table-driven implementation.
std::uint8_t crc8_bitwise(std::uint8_t crc, const std::uint8_t* d, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    for (int b = 7; b >= 0; --b) {
      const unsigned in = (d[i] >> b) & 1U;
      const unsigned top = (crc >> 7) & 1U;
      crc = static_cast<std::uint8_t>((crc << 1) & 0xFF);
      if ((in ^ top) != 0U) {
        crc = static_cast<std::uint8_t>(crc ^ 0x1D);
      }
    }
  }
  return crc;
}

TEST(E2eCrc, CheckValueInitZeroIs0x37) { EXPECT_EQ(crc8_sae_j1850_zero(kCheck, 9), 0x37); }

TEST(E2eCrc, AutosarVariantCheckValueIs0x4B) { EXPECT_EQ(crc8_sae_j1850_autosar(kCheck, 9), 0x4B); }

TEST(E2eCrc, EmptyInputKeepsInit) {
  EXPECT_EQ(crc8_sae_j1850_zero(kCheck, 0), 0x00);
  EXPECT_EQ(crc8_sae_j1850_autosar(kCheck, 0), 0x00);  // 0xFF ^ 0xFF
}

TEST(E2eCrc, TableMatchesBitSerialReference) {
  std::uint8_t buf[256];
  for (int i = 0; i < 256; ++i) {
    buf[i] = static_cast<std::uint8_t>(i * 37 + 11);
  }
  for (std::size_t n = 0; n <= 256; n += 17) {
    EXPECT_EQ(crc8_sae_j1850_update(0x00, buf, n), crc8_bitwise(0x00, buf, n)) << n;
    EXPECT_EQ(crc8_sae_j1850_update(0xFF, buf, n), crc8_bitwise(0xFF, buf, n)) << n;
  }
  // A single byte 0x01 with init 0: 0x01 shifted 8 times through poly 0x1D = table[1] = 0x1D.
  const std::uint8_t one = 0x01;
  EXPECT_EQ(crc8_sae_j1850_zero(&one, 1), 0x1D);
}

TEST(E2eProtect, CrcCoversDataIdLowHighThenPayloadAfterByte0) {
  std::uint8_t frame[8] = {0xAA, 0xF0, 1, 2, 3, 4, 5, 6};
  ASSERT_TRUE(e2e_protect(0x1234, 7, frame, 8));
  EXPECT_EQ(frame[1], 0xF7);  // high nibble kept, counter 7 in the low nibble
  const std::uint8_t expected_input[] = {0x34, 0x12, 0xF7, 1, 2, 3, 4, 5, 6};
  EXPECT_EQ(frame[0], crc8_bitwise(0x00, expected_input, sizeof expected_input));
  EXPECT_EQ(frame[0], e2e_compute_crc(0x1234, frame, 8));
}

TEST(E2eProtect, CounterIsModulo15AndRejectsShortFrames) {
  std::uint8_t frame[8] = {};
  ASSERT_TRUE(e2e_protect(0x1100, 15, frame, 8));
  EXPECT_EQ(frame[1] & 0x0F, 0);  // 15 mod 15
  std::uint8_t one[1] = {0x55};
  EXPECT_FALSE(e2e_protect(0x1100, 1, one, 1));
  EXPECT_EQ(one[0], 0x55);
  EXPECT_FALSE(e2e_protect(0x1100, 1, nullptr, 8));
}

TEST(E2eProtect, SenderCountsZeroToFourteenAndWraps) {
  E2eSender sender(0x1200);
  std::uint8_t frame[8] = {};
  for (int i = 0; i < 16; ++i) {
    ASSERT_TRUE(sender.protect(frame, 8));
    EXPECT_EQ(e2e_counter_of(frame), i % 15) << i;
  }
  EXPECT_EQ(sender.next_counter(), 1);
}

class E2eReceiverTest : public ::testing::Test {
 protected:
  static constexpr std::uint16_t kId = 0x1300;
  E2eReceiver rx_{E2eConfig{kId, 2, 50}};

  E2eStatus send(std::uint8_t counter, std::uint32_t now, std::uint8_t payload = 0x42) {
    std::uint8_t f[8] = {0, 0, payload, 1, 2, 3, 4, 5};
    EXPECT_TRUE(e2e_protect(kId, counter, f, 8));
    return rx_.check(f, 8, now);
  }
};

TEST_F(E2eReceiverTest, EveryOutcomeWithCounters) {
  EXPECT_EQ(send(0, 0), E2eStatus::initial);
  EXPECT_EQ(send(1, 10), E2eStatus::ok);
  EXPECT_EQ(send(1, 20), E2eStatus::repeated);       // delta 0
  EXPECT_EQ(send(3, 30), E2eStatus::ok_some_lost);     // delta 2 = max_delta_counter
  EXPECT_EQ(send(6, 40), E2eStatus::wrong_sequence);  // delta 3 > 2
  EXPECT_EQ(send(7, 50), E2eStatus::ok);             // resynchronised on 6
  std::uint8_t f[8] = {0, 0, 9, 9, 9, 9, 9, 9};
  ASSERT_TRUE(e2e_protect(kId, 8, f, 8));
  f[5] ^= 0x04;  // one flipped payload bit
  EXPECT_EQ(rx_.check(f, 8, 60), E2eStatus::wrong_crc);
  EXPECT_EQ(send(8, 70), E2eStatus::ok);  // the corrupted frame did not move the reference

  EXPECT_EQ(rx_.count(E2eStatus::initial), 1U);
  EXPECT_EQ(rx_.count(E2eStatus::ok), 3U);
  EXPECT_EQ(rx_.count(E2eStatus::repeated), 1U);
  EXPECT_EQ(rx_.count(E2eStatus::ok_some_lost), 1U);
  EXPECT_EQ(rx_.count(E2eStatus::wrong_sequence), 1U);
  EXPECT_EQ(rx_.count(E2eStatus::wrong_crc), 1U);
  EXPECT_EQ(rx_.error_count(), 3U);  // repeated + wrong sequence + wrong crc
}

TEST_F(E2eReceiverTest, CounterWrapsFrom14To0) {
  EXPECT_EQ(send(13, 0), E2eStatus::initial);
  EXPECT_EQ(send(14, 10), E2eStatus::ok);
  EXPECT_EQ(send(0, 20), E2eStatus::ok);        // (0 + 15 - 14) % 15 = 1
  EXPECT_EQ(send(2, 30), E2eStatus::ok_some_lost);  // delta 2
}

TEST_F(E2eReceiverTest, WrongDataIdIsWrongCrc) {
  std::uint8_t f[8] = {};
  ASSERT_TRUE(e2e_protect(kId + 1, 0, f, 8));  // a frame of another message with the same bytes
  EXPECT_EQ(rx_.check(f, 8, 0), E2eStatus::wrong_crc);
  EXPECT_EQ(rx_.check(f, 1, 0), E2eStatus::wrong_crc);  // too short to carry CRC + counter
  EXPECT_EQ(rx_.check(nullptr, 8, 0), E2eStatus::wrong_crc);
}

TEST_F(E2eReceiverTest, CounterFifteenIsWrongSequence) {
  std::uint8_t f[8] = {0, 0x0F, 1, 2, 3, 4, 5, 6};
  f[0] = e2e_compute_crc(kId, f, 8);  // valid CRC around an invalid counter
  EXPECT_EQ(rx_.check(f, 8, 0), E2eStatus::wrong_sequence);
}

TEST_F(E2eReceiverTest, TimeoutIsNoDataOnceThenInitialAgain) {
  rx_.reset(0);
  EXPECT_EQ(send(4, 5), E2eStatus::initial);
  EXPECT_EQ(rx_.poll(54), E2eStatus::ok);      // 49 ms since the last usable frame < 50
  EXPECT_EQ(rx_.poll(55), E2eStatus::no_data);  // 50 ms: timeout
  EXPECT_EQ(rx_.poll(90), E2eStatus::no_data);
  EXPECT_TRUE(rx_.timed_out());
  EXPECT_EQ(rx_.count(E2eStatus::no_data), 1U);  // one timeout episode
  EXPECT_EQ(send(5, 100), E2eStatus::initial);  // sequence restarts after a timeout
  EXPECT_FALSE(rx_.timed_out());
  EXPECT_EQ(rx_.poll(120), E2eStatus::ok);
}

TEST_F(E2eReceiverTest, RepeatedFramesDoNotFeedTheTimeout) {
  rx_.reset(0);
  EXPECT_EQ(send(1, 0), E2eStatus::initial);
  EXPECT_EQ(send(1, 30), E2eStatus::repeated);
  EXPECT_EQ(send(1, 45), E2eStatus::repeated);
  EXPECT_EQ(rx_.poll(50), E2eStatus::no_data);  // stale data for 50 ms is a timeout
}

TEST_F(E2eReceiverTest, NoFrameAtAllTimesOutFromReset) {
  rx_.reset(1000);
  EXPECT_EQ(rx_.poll(1049), E2eStatus::ok);
  EXPECT_EQ(rx_.poll(1050), E2eStatus::no_data);
}

TEST_F(E2eReceiverTest, ClockWrapIsHandled) {
  rx_.reset(0xFFFFFFF0U);
  EXPECT_EQ(send(0, 0xFFFFFFF0U), E2eStatus::initial);
  EXPECT_EQ(rx_.poll(0x00000010U), E2eStatus::ok);  // 32 ms later across the wrap
  EXPECT_EQ(rx_.poll(0x00000022U), E2eStatus::no_data);  // 50 ms later
}

}  // namespace
}  // namespace gw::fw

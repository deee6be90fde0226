// Fuzz-style robustness: 200k random frames (fixed seed) through the decoders of both
// nodes. Nothing crashes (the suite runs under ASan/UBSan), every frame is either accepted
// or dropped with exactly one counted reason, and each verdict matches an independent oracle.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/can_codec/frame_decoder.hpp"
#include "firmware/e2e/e2e_profile.hpp"

namespace gw::fw {
namespace {

constexpr int kIterations = 200000;

hal::CanFrame random_frame(std::mt19937& rng) {
  std::uniform_int_distribution<int> pct(0, 99);
  std::uniform_int_distribution<int> byte(0, 255);
  hal::CanFrame f;
  if (pct(rng) < 70) {  // mostly known IDs, so the deeper checks are reached
    f.id = dbc::kMessages[std::uniform_int_distribution<std::size_t>(0, dbc::kMessageCount - 1)(rng)].id;
  } else {
    f.id = std::uniform_int_distribution<std::uint32_t>(0, 0x1FFFFFFF)(rng) & (pct(rng) < 50 ? 0x7FFU : 0x1FFFFFFFU);
  }
  f.extended = pct(rng) < 3;
  f.rtr = pct(rng) < 2;
  f.fd = pct(rng) < 2;
  f.len = static_cast<std::uint8_t>(pct(rng) < 80 ? 8 : std::uniform_int_distribution<int>(0, f.fd ? 64 : 8)(rng));
  for (auto& d : f.data) {
    d = static_cast<std::uint8_t>(byte(rng));
  }
  const int index = dbc::find_message_index(f.id);
  if (index >= 0 && dbc::kMessages[index].has_e2e && f.len >= 2 && pct(rng) < 60) {
    // A valid CRC around random content: reaches the sequence and range checks.
    (void)e2e_protect(dbc::kMessages[index].e2e_data_id, static_cast<std::uint8_t>(byte(rng) % 15), f.data, f.len);
  }
  return f;
}

void fuzz(dbc::Node node, unsigned seed) {
  std::mt19937 rng(seed);
  FrameDecoder dec(node);
  int handled = 0;
  int accepted = 0;
  for (int i = 0; i < kIterations; ++i) {
    const hal::CanFrame f = random_frame(rng);
    int calls = 0;
    const auto now = static_cast<std::uint32_t>(i);
    const DecodeResult r = dec.decode(f, now, [&calls](const auto&) { ++calls; });
    handled += calls;
    accepted += r.accepted ? 1 : 0;
    if (i % 1000 == 0) {
      (void)dec.poll_timeouts(now);
    }
    // Oracle for the stateless checks, in the decoder's order.
    const int index = dbc::find_message_index(f.id);
    if (f.extended || f.rtr) {
      ASSERT_EQ(r.reason, DropReason::bad_format);
      continue;
    }
    if (index < 0) {
      ASSERT_EQ(r.reason, DropReason::unknown_id);
      continue;
    }
    const dbc::MessageInfo& info = dbc::kMessages[index];
    if (f.fd && !info.is_fd) {  // CAN FD only where the DBC's VFrameFormat says so
      ASSERT_EQ(r.reason, DropReason::bad_format);
      continue;
    }
    if ((info.receivers & (1U << static_cast<unsigned>(node))) == 0U) {
      ASSERT_EQ(r.reason, DropReason::not_receiver);
      continue;
    }
    if (!info.is_iso_tp && f.fd != info.is_fd) {
      ASSERT_EQ(r.reason, DropReason::bad_format);
      continue;
    }
    // ISO-TP: 1..8 bytes classic, 1..DLC as CAN FD frames on a CAN FD message.
    const bool dlc_ok = info.is_iso_tp ? (f.len >= 1 && f.len <= (f.fd ? info.dlc : 8)) : f.len == info.dlc;
    if (!dlc_ok) {
      ASSERT_EQ(r.reason, DropReason::wrong_dlc);
      continue;
    }
    if (info.has_e2e && f.data[0] != e2e_compute_crc(info.e2e_data_id, f.data, f.len)) {
      ASSERT_EQ(r.reason, DropReason::bad_crc);
      continue;
    }
    if (r.accepted && !info.is_iso_tp) {
      double values[16];
      ASSERT_EQ(dbc::unpack_physical(f.id, f.data, f.len, values, 16), dbc::Status::ok);
      ASSERT_EQ(calls, 1);
    } else if (!r.accepted) {
      ASSERT_TRUE(r.reason == DropReason::bad_sequence || r.reason == DropReason::out_of_range)
          << to_string(r.reason);
      if (r.reason == DropReason::out_of_range) {
        double values[16];
        ASSERT_EQ(dbc::unpack_physical(f.id, f.data, f.len, values, 16), dbc::Status::out_of_range);
      }
      ASSERT_EQ(calls, 0);
    }
  }
  EXPECT_EQ(dec.accepted() + dec.total_drops(), static_cast<std::uint32_t>(kIterations));
  EXPECT_EQ(dec.accepted(), static_cast<std::uint32_t>(accepted));
  for (std::size_t k = 0; k < static_cast<std::size_t>(DropReason::count); ++k) {
    EXPECT_GT(dec.drops(static_cast<DropReason>(k)), 0U) << to_string(static_cast<DropReason>(k));
  }
  EXPECT_GT(accepted, 1000);
  EXPECT_GT(handled, 100);
  std::printf("node %u: accepted %u, dropped unknown_id %u bad_format %u not_receiver %u wrong_dlc %u bad_crc %u "
              "bad_sequence %u out_of_range %u\n",
              static_cast<unsigned>(node), dec.accepted(), dec.drops(DropReason::unknown_id),
              dec.drops(DropReason::bad_format), dec.drops(DropReason::not_receiver), dec.drops(DropReason::wrong_dlc),
              dec.drops(DropReason::bad_crc), dec.drops(DropReason::bad_sequence), dec.drops(DropReason::out_of_range));
}

TEST(FrameDecoderFuzz, EcuDecoderSurvivesRandomFrames) { fuzz(dbc::Node::ecu, 1234U); }

TEST(FrameDecoderFuzz, HostDecoderSurvivesRandomFrames) { fuzz(dbc::Node::host, 98765U); }

TEST(FrameDecoderFuzz, EveryTypedDecoderSurvivesRandomPayloads) {
  std::mt19937 rng(4242U);
  std::uniform_int_distribution<int> byte(0, 255);
  int ok = 0;
  int out_of_range = 0;
  for (int i = 0; i < kIterations; ++i) {
    const dbc::MessageInfo& m = dbc::kMessages[static_cast<std::size_t>(i) % dbc::kMessageCount];
    std::uint8_t data[8];
    for (auto& d : data) {
      d = static_cast<std::uint8_t>(byte(rng));
    }
    const auto len = static_cast<std::uint8_t>(i % 9 == 0 ? i % 8 : 8);
    const dbc::Status s = dbc::unpack_visit(m.id, data, len, [](const auto&) {});
    if (len != m.dlc) {
      ASSERT_EQ(s, dbc::Status::wrong_dlc);
    } else {
      ASSERT_TRUE(s == dbc::Status::ok || s == dbc::Status::out_of_range);
      (s == dbc::Status::ok ? ok : out_of_range)++;
    }
  }
  EXPECT_GT(ok, 1000);
  EXPECT_GT(out_of_range, 1000);
}

}  // namespace
}  // namespace gw::fw

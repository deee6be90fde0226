// The trace line parser (every candump form), the in-place candump formatter, the exact
// bit-stuffed frame length, and the trace tool's raw signal decoding against the generated
// codecs.
#include <gtest/gtest.h>

#include <random>

#include "can_dbc/greenwave_dbc.hpp"
#include "sim_host/trace/bus_load.hpp"
#include "sim_host/trace/candump_format.hpp"
#include "sim_host/trace/trace_line.hpp"
#include "tools/trace/signal_decode.hpp"

namespace gw::sim::trace {
namespace {

LineKind parse(std::string_view s, TraceLine& t) {
  const char* err = nullptr;
  return parse_trace_line(s, t, err);
}

TEST(TraceLine, AllCandumpForms) {
  TraceLine t;
  ASSERT_EQ(parse("(1700000000.123456) gw01 123#DEADBEEF", t), LineKind::frame);
  EXPECT_EQ(t.timestamp_us, 1700000000123456ULL);
  EXPECT_EQ(t.iface, "gw01");
  EXPECT_EQ(t.frame.len, 4);
  // candump stdout with -ta, and without a timestamp.
  ASSERT_EQ(parse(" (1700000000.123456)  gw01  123   [4]  DE AD BE EF", t), LineKind::frame);
  EXPECT_TRUE(t.has_timestamp);
  EXPECT_EQ(t.frame.id, 0x123U);
  EXPECT_EQ(t.frame.data[3], 0xEF);
  ASSERT_EQ(parse("  gw02  1ABCDEF0   [2]  01 02  '..'", t), LineKind::frame);
  EXPECT_FALSE(t.has_timestamp);
  EXPECT_TRUE(t.frame.extended);
  EXPECT_EQ(t.iface, "gw02");
  ASSERT_EQ(parse("  gw02  321   [3]  remote request", t), LineKind::frame);
  EXPECT_TRUE(t.frame.rtr);
  EXPECT_EQ(t.frame.len, 3);
  ASSERT_EQ(parse("(1.000000) gw01 321#R3", t), LineKind::frame);
  EXPECT_TRUE(t.frame.rtr);
  // CAN FD "##" with flags, and the stdout form with more than 8 bytes.
  ASSERT_EQ(parse("(1.000000) gw01 7FF##5000102030405060708090A0B", t), LineKind::frame);
  EXPECT_TRUE(t.frame.fd);
  EXPECT_EQ(t.frame.fd_flags, 0x01);
  EXPECT_EQ(t.frame.len, 12);
  ASSERT_EQ(parse("  gw01  7FF  [12]  00 01 02 03 04 05 06 07 08 09 0A 0B", t), LineKind::frame);
  EXPECT_TRUE(t.frame.fd);
  EXPECT_EQ(t.frame.len, 12);
  // Error frames: CAN_ERR_FLAG in the 8-digit ID.
  ASSERT_EQ(parse("(1.000000) gw01 20000080#0000000000000000", t), LineKind::error);
  EXPECT_EQ(t.frame.id, 0x80U);
  EXPECT_EQ(parse("", t), LineKind::skip);
  EXPECT_EQ(parse("# comment", t), LineKind::skip);
}

TEST(TraceLine, MalformedLinesSayWhat) {
  struct Case {
    const char* line;
    const char* why;
  };
  const Case cases[] = {
      {"(1.00000) gw01 123#00", "timestamp is not (<seconds>.<6-digit microseconds>)"},
      {"(1.000000 gw01 123#00", "timestamp has no closing ')'"},
      {"(1.000000) gw01 12#00", "CAN ID must have 3 (standard) or 8 (extended) hex digits"},
      {"(1.000000) gw01 1G3#00", "CAN ID is not hex"},
      {"(1.000000) gw01 123#0", "odd number of hex digits in data"},
      {"(1.000000) gw01 123#zz", "data is not hex"},
      {"(1.000000) gw01 123#000102030405060708", "classic CAN data longer than 8 bytes"},
      {"(1.000000) gw01 900#00", "standard id > 0x7FF"},
      {"(1.000000) gw01", "no frame after the interface name"},
      {"(1.000000) gw01 123#00 trailing", "unexpected text after the frame"},
      {"  gw01  123   [4]  DE AD", "fewer data bytes than '[len]'"},
      {"  gw01  123   [1]  DE AD", "more data bytes than '[len]'"},
      {"garbage", "no frame after the interface name"},
  };
  for (const auto& c : cases) {
    TraceLine t;
    const char* err = nullptr;
    EXPECT_EQ(parse_trace_line(c.line, t, err), LineKind::bad) << c.line;
    EXPECT_STREQ(err, c.why) << c.line;
  }
}

TEST(TraceLine, InPlaceFormatEqualsTheReference) {
  std::mt19937 rng(7);
  char buf[kMaxCandumpLine];
  for (int i = 0; i < 2000; ++i) {
    hal::CanFrame f;
    f.extended = rng() % 3 == 0;
    f.id = static_cast<std::uint32_t>(rng()) & (f.extended ? 0x1FFFFFFFU : 0x7FFU);
    f.fd = rng() % 4 == 0;
    f.rtr = !f.fd && rng() % 10 == 0;
    static constexpr std::uint8_t kFdLens[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
    f.len = f.fd ? kFdLens[rng() % 16] : static_cast<std::uint8_t>(rng() % 9);
    if (f.fd) f.fd_flags = static_cast<std::uint8_t>(rng() % 4);
    for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
    if (f.rtr) std::fill(std::begin(f.data), std::end(f.data), 0);
    const std::uint64_t ts = rng() % 2 ? rng() : 1700000000000000ULL + rng();
    const std::size_t n = format_candump_line_to(buf, ts, "gw17", f);
    EXPECT_EQ(std::string(buf, n), format_candump_line(ts, "gw17", f) + "\n");
    TraceLine t;
    ASSERT_EQ(parse(std::string_view(buf, n - 1), t), LineKind::frame) << std::string(buf, n);
    EXPECT_EQ(t.timestamp_us, ts);
    EXPECT_EQ(t.frame.id, f.id);
    EXPECT_EQ(t.frame.len, f.len);
  }
  // Second counts at the digit-pair boundaries of the timestamp formatter.
  hal::CanFrame f;
  f.id = 0x123;
  f.len = 2;
  for (const std::uint64_t ts : {0ULL, 999'999ULL, 1'000'000ULL, 9'999'999ULL, 10'000'000ULL, 99'999'999ULL,
                                 100'000'000ULL, 999'999'999ULL, 1'000'000'000ULL, 18446744073709551615ULL}) {
    const std::size_t n = format_candump_line_to(buf, ts, "gw17", f);
    EXPECT_EQ(std::string(buf, n), format_candump_line(ts, "gw17", f) + "\n") << ts;
  }
}

TEST(TraceBusLoad, ExactBitsLieBetweenUnstuffedAndWorstCase) {
  std::mt19937 rng(3);
  for (int i = 0; i < 5000; ++i) {
    hal::CanFrame f;
    f.extended = rng() % 2 == 0;
    f.id = static_cast<std::uint32_t>(rng()) & (f.extended ? 0x1FFFFFFFU : 0x7FFU);
    f.len = static_cast<std::uint8_t>(rng() % 9);
    for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
    const std::uint32_t unstuffed = (f.extended ? 67U : 47U) + 8U * f.len;
    const std::uint32_t e = exact_bits(f);
    EXPECT_GE(e, unstuffed);
    EXPECT_LE(e, worst_case_bits(f));
  }
  // A hand-counted frame: ID 0x000, DLC 0: SOF..DLC are 19 dominant bits and the CRC-15 of
  // zeros is 0, so 34 zeros; a recessive stuff bit follows every 5 of them (the stuff bit
  // starts a run of its own): 6 stuff bits, then 13 unstuffed bits (CRC delimiter, ACK,
  // EOF, intermission).
  hal::CanFrame z;
  EXPECT_EQ(exact_bits(z), 34U + 6U + 13U);
}

TEST(TraceSignalDecode, EqualsTheGeneratedCodecsOnRandomPayloads) {
  std::mt19937 rng(11);
  for (std::size_t k = 0; k < gw::dbc::kMessageCount; ++k) {
    const auto& m = gw::dbc::kMessages[k];
    int ok = 0;
    for (int i = 0; i < 3000; ++i) {
      hal::CanFrame f;
      f.id = m.id;
      f.len = i % 50 == 0 ? static_cast<std::uint8_t>(rng() % 9) : m.dlc;
      for (int b = 0; b < 8; ++b) f.data[b] = static_cast<std::uint8_t>(rng());
      std::int64_t raws[64];
      double values[64];
      const auto mine = gw::tools::check_frame(m, f, raws);
      // A CAN FD ISO-TP message takes padded frames of 8 up to its DLC (classic or CAN FD plan
      // transfer); the generated codec wants the DLC, so the reference reads them zero-padded.
      const bool fd_iso_tp = m.is_iso_tp && m.is_fd && f.len >= 8 && f.len <= m.dlc;
      const auto ref = gw::dbc::unpack_physical(m.id, f.data, fd_iso_tp ? m.dlc : f.len, values, 64);
      ASSERT_EQ(mine, ref) << m.name << " frame " << i;
      if (ref != gw::dbc::Status::ok) continue;
      ++ok;
      for (std::size_t s = 0; s < m.signal_count; ++s)
        EXPECT_DOUBLE_EQ(gw::tools::physical(m.signals[s], raws[s]), values[s]) << m.name << "." << m.signals[s].name;
    }
    EXPECT_GT(ok, 0) << m.name;
  }
}

TEST(TraceSignalDecode, ExactDecimalPrinting) {
  gw::dbc::SignalInfo s{"X", 0, 16, false, true, 0.01, 0.0, -300, 300, -30000, 30000, "m/s", false, nullptr, 0};
  const auto fmt = gw::tools::signal_format(s);
  EXPECT_EQ(fmt.decimals, 2);
  std::FILE* f = std::tmpfile();
  {
    gw::tools::OutBuffer out(f);
    for (std::int64_t raw : {1234, -5, 100, 0, -30000}) {
      gw::tools::put_value(out, s, fmt, raw);
      out.put(' ');
    }
  }
  std::rewind(f);
  char text[128] = {};
  ASSERT_NE(std::fgets(text, sizeof text, f), nullptr);
  std::fclose(f);
  EXPECT_STREQ(text, "12.34 -0.05 1 0 -300 ");
}

}  // namespace
}  // namespace gw::sim::trace

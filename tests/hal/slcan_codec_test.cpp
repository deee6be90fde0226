// SLCAN line formatting and parsing (hal/slcan/slcan_codec): every frame kind formatted as the
// CAN232 manual writes it and parsed back, commands and replies, and every bad line counted
// under its own name, whatever the chunking of the bytes.
#include "hal/slcan/slcan_codec.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

namespace gw::hal::slcan {
namespace {

std::string format(const CanFrame& f) {
  std::uint8_t out[kMaxLineBytes];
  const std::size_t n = format_frame(f, out);
  return std::string(reinterpret_cast<const char*>(out), n);
}

CanFrame frame(std::uint32_t id, bool ext, bool rtr, std::vector<std::uint8_t> data, std::uint8_t rtr_len = 0) {
  CanFrame f;
  f.id = id;
  f.extended = ext;
  f.rtr = rtr;
  if (rtr) {
    f.len = rtr_len;
  } else {
    f.len = static_cast<std::uint8_t>(data.size());
    for (std::size_t i = 0; i < data.size(); ++i) f.data[i] = data[i];
  }
  return f;
}

struct Collect final : LineSink {
  std::vector<Line> lines;
  void on_line(const Line& l) override { lines.push_back(l); }
};

std::vector<Line> parse_all(const std::string& text, std::size_t chunk = 0) {
  LineParser p;
  Collect c;
  const auto* b = reinterpret_cast<const std::uint8_t*>(text.data());
  if (chunk == 0) {
    p.feed(b, text.size(), c);
  } else {
    for (std::size_t i = 0; i < text.size(); i += chunk) p.feed(b + i, std::min(chunk, text.size() - i), c);
  }
  return c.lines;
}

Line one(const std::string& line_text) {
  const auto lines = parse_all(line_text);
  EXPECT_EQ(lines.size(), 1U) << line_text;
  return lines.empty() ? Line{} : lines[0];
}

bool same(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.len == b.len && a.extended == b.extended && a.rtr == b.rtr && !a.fd && !b.fd &&
         (a.rtr || std::memcmp(a.data, b.data, a.len) == 0);
}

TEST(SlcanCodec, FormatsEveryFrameKindAsTheManualDoes) {
  EXPECT_EQ(format(frame(0x123, false, false, {0x11, 0x22})), "t12321122\r");
  EXPECT_EQ(format(frame(0x000, false, false, {})), "t0000\r");
  EXPECT_EQ(format(frame(0x7FF, false, false, {0xDE, 0xAD, 0xBE, 0xEF, 0x01, 0x23, 0x45, 0x67})),
            "t7FF8DEADBEEF01234567\r");
  EXPECT_EQ(format(frame(0x12345678, true, false, {0xAB})), "T123456781AB\r");
  EXPECT_EQ(format(frame(0x1FFFFFFF, true, false, {})), "T1FFFFFFF0\r");
  EXPECT_EQ(format(frame(0x12, false, true, {}, 5)), "r0125\r");
  EXPECT_EQ(format(frame(0x1ABCDE, true, true, {}, 8)), "R001ABCDE8\r");
  EXPECT_EQ(format(frame(0x7FF, false, true, {}, 0)), "r7FF0\r");
}

TEST(SlcanCodec, EveryKindAndDlcRoundTrips) {
  int checked = 0;
  for (bool ext : {false, true}) {
    for (bool rtr : {false, true}) {
      for (std::uint32_t id : {0U, 1U, 0x555U, 0x7FFU, 0x12345U, 0x1FFFFFFFU}) {
        if (!ext && id > 0x7FF) continue;
        for (std::uint8_t len = 0; len <= 8; ++len) {
          std::vector<std::uint8_t> data;
          for (std::uint8_t i = 0; i < len; ++i) data.push_back(static_cast<std::uint8_t>(0x5A ^ (i * 37) ^ id));
          const CanFrame f = frame(id, ext, rtr, data, len);
          const std::string line = format(f);
          ASSERT_FALSE(line.empty());
          for (std::size_t chunk : {0U, 1U, 3U}) {
            const auto got = parse_all(line, chunk);
            ASSERT_EQ(got.size(), 1U) << line;
            ASSERT_EQ(got[0].kind, LineKind::frame) << line;
            EXPECT_TRUE(same(got[0].frame, f)) << line;
          }
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 2 * 4 * 9 + 2 * 6 * 9);
}

TEST(SlcanCodec, LowerCaseHexAndLineFeedsAfterCrAreAccepted) {
  const auto lines = parse_all("t1ab2beef\r\nT0000abcd1ff\r\n");
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_EQ(lines[0].frame.id, 0x1ABU);
  EXPECT_EQ(lines[0].frame.data[0], 0xBE);
  EXPECT_EQ(lines[0].frame.data[1], 0xEF);
  EXPECT_EQ(lines[1].frame.id, 0xABCDU);
  EXPECT_TRUE(lines[1].frame.extended);
  EXPECT_EQ(lines[1].frame.data[0], 0xFF);
}

TEST(SlcanCodec, CommandsAndReplies) {
  EXPECT_EQ(one("O\r").kind, LineKind::command);
  EXPECT_EQ(one("O\r").command, Command::open);
  EXPECT_EQ(one("C\r").command, Command::close);
  for (int n = 0; n <= 8; ++n) {
    const Line l = one("S" + std::to_string(n) + "\r");
    EXPECT_EQ(l.kind, LineKind::command);
    EXPECT_EQ(l.command, Command::bitrate);
    EXPECT_EQ(l.bitrate_code, n);
  }
  EXPECT_EQ(one("V\r").command, Command::version);
  EXPECT_EQ(one("N\r").command, Command::serial_number);
  EXPECT_EQ(one("F\r").command, Command::status_flags);

  EXPECT_EQ(one("\r").kind, LineKind::reply);
  EXPECT_EQ(one("\r").reply, Reply::ok);
  EXPECT_EQ(one("\a").reply, Reply::error);
  EXPECT_EQ(one("z\r").reply, Reply::sent_standard);
  EXPECT_EQ(one("Z\r").reply, Reply::sent_extended);
  const Line v = one("V1013\r");
  EXPECT_EQ(v.reply, Reply::version);
  EXPECT_STREQ(v.info, "1013");
  const Line sn = one("NA1b2\r");
  EXPECT_EQ(sn.reply, Reply::serial_number);
  EXPECT_STREQ(sn.info, "A1b2");
  const Line fl = one("F8c\r");
  EXPECT_EQ(fl.reply, Reply::status_flags);
  EXPECT_EQ(fl.flags, 0x8C);
}

struct BadCase {
  const char* text;
  LineError error;
};

TEST(SlcanCodec, EveryBadLineIsCountedByName) {
  const BadCase cases[] = {
      {"x123\r", LineError::garbage},             // unknown first character
      {"#\r", LineError::garbage},
      {"\x01\x02\r", LineError::garbage},         // control bytes
      {"t12G1AA\r", LineError::garbage},          // bad hex in the ID
      {"t1231ZZ\r", LineError::garbage},          // bad hex in the data
      {"t123X\r", LineError::garbage},            // DLC not a hex digit
      {"z1\r", LineError::garbage},
      {"t1232AA\r", LineError::truncated},        // data shorter than the DLC
      {"t12\r", LineError::truncated},            // ID cut short
      {"t123\r", LineError::truncated},           // no DLC
      {"T1234\r", LineError::truncated},
      {"t1231AABB\r", LineError::overlong},       // data longer than the DLC
      {"r1230AA\r", LineError::overlong},         // a remote frame with data
      {"t1238001122334455667788\r", LineError::overlong},
      {"t1239001122334455667788\r", LineError::dlc_too_large},
      {"t123A\r", LineError::dlc_too_large},
      {"T123456789\r", LineError::dlc_too_large},
      {"t8000\r", LineError::id_out_of_range},
      {"T200000000\r", LineError::id_out_of_range},
      {"R300000000\r", LineError::id_out_of_range},
      {"S9\r", LineError::invalid_command},
      {"S\r", LineError::invalid_command},
      {"Ox\r", LineError::invalid_command},
      {"L\r", LineError::invalid_command},       // listen only: not implemented
      {"Z1\r", LineError::invalid_command},      // time stamps: not implemented
      {"s031C\r", LineError::invalid_command},
      {"V12\r", LineError::invalid_command},
      {"F1\r", LineError::invalid_command},
  };
  for (const auto& c : cases) {
    LineParser p;
    Collect sink;
    const std::string t = c.text;
    p.feed(reinterpret_cast<const std::uint8_t*>(t.data()), t.size(), sink);
    ASSERT_EQ(sink.lines.size(), 1U) << t;
    EXPECT_EQ(sink.lines[0].kind, LineKind::bad) << t;
    EXPECT_EQ(sink.lines[0].error, c.error) << t << ": got " << to_string(sink.lines[0].error);
    const LineCounts& k = p.counts();
    EXPECT_EQ(k.lines, 1U);
    EXPECT_EQ(k.garbage, c.error == LineError::garbage ? 1U : 0U) << t;
    EXPECT_EQ(k.truncated, c.error == LineError::truncated ? 1U : 0U) << t;
    EXPECT_EQ(k.overlong, c.error == LineError::overlong ? 1U : 0U) << t;
    EXPECT_EQ(k.dlc_too_large, c.error == LineError::dlc_too_large ? 1U : 0U) << t;
    EXPECT_EQ(k.id_out_of_range, c.error == LineError::id_out_of_range ? 1U : 0U) << t;
    EXPECT_EQ(k.invalid_commands, c.error == LineError::invalid_command ? 1U : 0U) << t;
    EXPECT_EQ(k.frames + k.commands + k.replies, 0U) << t;
  }
}

TEST(SlcanCodec, AnOverlongLineIsDiscardedToItsTerminatorAndCountedOnce) {
  const std::string flood(500, '7');
  const auto lines = parse_all("t123" + flood + "\rt1230\r", 7);
  ASSERT_EQ(lines.size(), 2U);
  EXPECT_EQ(lines[0].error, LineError::overlong);
  EXPECT_EQ(lines[1].kind, LineKind::frame);
  // The longest legal line is accepted, one more character is not.
  EXPECT_EQ(one("T1FFFFFFF8" + std::string(16, 'A') + "\r").kind, LineKind::frame);
  EXPECT_EQ(one("T1FFFFFFF8" + std::string(17, 'A') + "\r").error, LineError::overlong);
}

TEST(SlcanCodec, ABelEndsALineAndIsAnErrorReplyOfItsOwn) {
  const auto lines = parse_all("t12\a\at1230\r");
  ASSERT_EQ(lines.size(), 4U);
  EXPECT_EQ(lines[0].error, LineError::truncated);
  EXPECT_EQ(lines[1].reply, Reply::error);
  EXPECT_EQ(lines[2].reply, Reply::error);
  EXPECT_EQ(lines[3].kind, LineKind::frame);
}

TEST(SlcanCodec, ParseLineRefusesMoreThanTheLongestLine) {
  const std::string s(kMaxLineChars + 1, 't');
  EXPECT_EQ(parse_line(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()).error, LineError::overlong);
}

TEST(SlcanCodec, FdAndInvalidFramesAreNotFormatted) {
  CanFrame fd;
  fd.fd = true;
  fd.len = 12;
  EXPECT_EQ(check_encodable(fd), EncodeError::fd_frame);
  fd.len = 8;  // an FD frame is refused even when its payload would fit a classic line
  EXPECT_EQ(check_encodable(fd), EncodeError::fd_frame);
  EXPECT_EQ(format(fd), "");
  CanFrame big = frame(0x800, false, false, {});
  EXPECT_EQ(check_encodable(big), EncodeError::invalid_frame);
  EXPECT_EQ(format(big), "");
  CanFrame long_classic = frame(0x100, false, false, {});
  long_classic.len = 9;
  EXPECT_EQ(check_encodable(long_classic), EncodeError::invalid_frame);
}

TEST(SlcanCodec, CommandAndReplyText) {
  std::uint8_t out[kMaxLineBytes];
  auto text = [&](std::size_t n) { return std::string(reinterpret_cast<const char*>(out), n); };
  EXPECT_EQ(text(format_command(Command::open, 0, out)), "O\r");
  EXPECT_EQ(text(format_command(Command::close, 0, out)), "C\r");
  EXPECT_EQ(text(format_command(Command::bitrate, 6, out)), "S6\r");
  EXPECT_EQ(format_command(Command::bitrate, 9, out), 0U);
  EXPECT_EQ(text(format_command(Command::version, 0, out)), "V\r");
  EXPECT_EQ(text(format_reply(Reply::ok, out)), "\r");
  EXPECT_EQ(text(format_reply(Reply::error, out)), "\a");
  EXPECT_EQ(text(format_reply(Reply::sent_standard, out)), "z\r");
  EXPECT_EQ(text(format_reply(Reply::sent_extended, out)), "Z\r");
  EXPECT_EQ(text(format_version_reply(10, 13, out)), "V1013\r");
  EXPECT_EQ(format_version_reply(100, 0, out), 0U);
  EXPECT_EQ(text(format_serial_reply("GW01", out)), "NGW01\r");
  EXPECT_EQ(format_serial_reply("G W1", out), 0U);
  EXPECT_EQ(text(format_flags_reply(0x09, out)), "F09\r");
}

TEST(SlcanCodec, BitrateCodesAreTheManualsTable) {
  EXPECT_EQ(bitrate_code(10000), 0);
  EXPECT_EQ(bitrate_code(500000), 6);
  EXPECT_EQ(bitrate_code(800000), 7);
  EXPECT_EQ(bitrate_code(1000000), 8);
  EXPECT_EQ(bitrate_code(750000), -1);
  EXPECT_EQ(bitrate_code(83300), -1);
  EXPECT_EQ(kBitrates[kDefaultBitrateCode], 500000U);
}

}  // namespace
}  // namespace gw::hal::slcan

// candump line format and parser, including bad input and a fuzz-style run.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "hal/can_status.hpp"
#include "sim_host/trace/candump_format.hpp"
#include "sim_host/trace/candump_reader.hpp"

namespace gw::sim::trace {
namespace {

hal::CanFrame make(std::uint32_t id, std::initializer_list<std::uint8_t> bytes, bool ext = false) {
  hal::CanFrame f;
  f.id = id;
  f.extended = ext;
  for (std::uint8_t b : bytes) f.data[f.len++] = b;
  return f;
}

TEST(TraceCandumpFormat, LinesAsCanUtilsWritesThem) {
  EXPECT_EQ(format_candump_line(1700000000123456ULL, "vcan0", make(0x123, {0xDE, 0xAD, 0xBE, 0xEF})),
            "(1700000000.123456) vcan0 123#DEADBEEF");
  EXPECT_EQ(format_candump_frame(make(0x5, {})), "005#");
  EXPECT_EQ(format_candump_frame(make(0x1ABCDEF, {0x01}, true)), "01ABCDEF#01");
  hal::CanFrame rtr = make(0x321, {});
  rtr.rtr = true;
  EXPECT_EQ(format_candump_frame(rtr), "321#R");
  rtr.len = 3;
  EXPECT_EQ(format_candump_frame(rtr), "321#R3");
  hal::CanFrame fd = make(0x7FF, {0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88, 0x99, 0xAA, 0xBB});
  fd.fd = true;
  fd.fd_flags = hal::kCanFdBrs;
  EXPECT_EQ(format_candump_frame(fd), "7FF##500112233445566778899AABB");  // FDF 4 | BRS 1
  fd.fd_flags = 0;
  EXPECT_EQ(format_candump_frame(fd).substr(0, 6), "7FF##4");
  EXPECT_EQ(format_candump_line(5, "x", make(1, {})), "(0.000005) x 001#");
}

TEST(TraceCandumpFormat, ParsesWhatCanUtilsAccepts) {
  CandumpRecord r;
  std::string err;
  ASSERT_TRUE(parse_candump_line("(1700000000.123456) vcan0 123#DE.AD.BE.EF\r", r, err)) << err;
  EXPECT_EQ(r.timestamp_us, 1700000000123456ULL);
  EXPECT_EQ(r.iface, "vcan0");
  EXPECT_EQ(r.frame.len, 4);
  EXPECT_EQ(r.frame.data[3], 0xEF);
  ASSERT_TRUE(parse_candump_line("(1.000000) can1 7FF##3a1", r, err)) << err;  // lower-case data too
  EXPECT_TRUE(r.frame.fd);
  EXPECT_EQ(r.frame.fd_flags, 0x03);
  EXPECT_EQ(r.frame.data[0], 0xA1);
  ASSERT_TRUE(parse_candump_line("(1.000000) can1 1FFFFFFF#R8", r, err)) << err;
  EXPECT_TRUE(r.frame.extended && r.frame.rtr);
  EXPECT_EQ(r.frame.len, 8);
}

struct BadLine {
  const char* line;
  const char* message;
};

TEST(TraceCandumpFormat, BadLinesSayWhatIsWrong) {
  const BadLine cases[] = {
      {"vcan0 123#00", "line does not start with '(timestamp)'"},
      {"(1700000000.123456 vcan0 123#00", "timestamp has no closing ')'"},
      {"(1700000000.12345) vcan0 123#00", "is not <seconds>.<6-digit microseconds>"},
      {"(17000x0000.123456) vcan0 123#00", "has a non-digit"},
      {"(1.000000) vcan0", "expected '<interface> <frame>'"},
      {"(1.000000) vcan0 12300", "no '#' between CAN ID and data"},
      {"(1.000000) vcan0 1234#00", "must have 3 (standard) or 8 (extended) hex digits"},
      {"(1.000000) vcan0 12G#00", "is not hex"},
      {"(1.000000) vcan0 800#00", "standard id > 0x7FF"},
      {"(1.000000) vcan0 3FFFFFFF#00", "error frames"},
      {"(1.000000) vcan0 123#001122334455667788", "classic CAN data longer than 8 bytes"},
      {"(1.000000) vcan0 123#0", "odd number of hex digits"},
      {"(1.000000) vcan0 123#ZZ", "data 'ZZ' is not hex"},
      {"(1.000000) vcan0 123#R9", "is not 0..8"},
      {"(1.000000) vcan0 123##", "lacks its flags nibble"},
      {"(1.000000) vcan0 123##4001122334455667788", "CAN FD len is not a valid DLC length"},
      {"(1.000000) vcan0 123#00 extra", "unexpected text after the frame"},
  };
  for (const auto& c : cases) {
    CandumpRecord r;
    std::string err;
    EXPECT_FALSE(parse_candump_line(c.line, r, err)) << c.line;
    EXPECT_NE(err.find(c.message), std::string::npos) << c.line << " -> " << err;
  }
  std::string fd65 = "(1.000000) vcan0 123##4";
  for (int i = 0; i < 65; ++i) fd65 += "00";
  CandumpRecord r;
  std::string err;
  EXPECT_FALSE(parse_candump_line(fd65, r, err));
  EXPECT_EQ(err, "CAN FD data longer than 64 bytes");
}

TEST(TraceCandumpReader, CountsAndSkipsMalformedLinesWithLineNumbers) {
  std::istringstream in(
      "(1.000000) vcan0 123#01\n"
      "\n"
      "# a comment\n"
      "garbage\n"
      "(2.000000) vcan0 124#0102\n"
      "(3.000000) vcan0 9999#00\n"
      "(4.000000) vcan0 125#\n");
  CandumpReader reader(in);
  CandumpRecord rec;
  std::vector<std::uint32_t> ids;
  while (reader.next(rec)) ids.push_back(rec.frame.id);
  EXPECT_EQ(ids, (std::vector<std::uint32_t>{0x123, 0x124, 0x125}));
  EXPECT_EQ(reader.malformed(), 2U);
  ASSERT_EQ(reader.errors().size(), 2U);
  EXPECT_EQ(reader.errors()[0].line, 4U);
  EXPECT_EQ(reader.errors()[1].line, 6U);
  EXPECT_EQ(reader.lines_read(), 7U);
}

// Fuzz-style: mutate valid lines and feed random bytes. The parser must never crash, and
// whatever it accepts must survive format -> parse unchanged.
TEST(TraceCandumpFuzz, RandomAndMutatedLines) {
  std::mt19937 rng(12345);
  const std::string seeds[] = {"(1700000000.123456) vcan0 123#DEADBEEF", "(1.000001) can0 1ABCDEF0#R4",
                               "(5.500000) v 7FF##5000102030405060708090A0B", "(0.000000) x 000#"};
  const std::string alphabet = "0123456789ABCDEFabcdefR#.() \r\t\x01\xFFxyz";
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string line = seeds[static_cast<std::size_t>(rng() % 4)];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = line.empty() ? 0 : rng() % line.size();
      const char c = alphabet[rng() % alphabet.size()];
      switch (rng() % 3) {
        case 0: if (!line.empty()) line[pos] = c; break;
        case 1: line.insert(pos, 1, c); break;
        default: if (!line.empty()) line.erase(pos, 1 + rng() % 3); break;
      }
    }
    if (i % 10 == 0) {  // pure noise
      line.clear();
      for (std::size_t n = rng() % 200; n > 0; --n) line += static_cast<char>(rng() % 256);
    }
    CandumpRecord r;
    std::string err;
    if (parse_candump_line(line, r, err)) {
      ++accepted;
      CandumpRecord again;
      ASSERT_TRUE(parse_candump_line(format_candump_line(r.timestamp_us, r.iface, r.frame), again, err)) << line;
      ASSERT_EQ(again.frame.id, r.frame.id);
      ASSERT_EQ(again.frame.len, r.frame.len);
      ASSERT_EQ(std::string(reinterpret_cast<const char*>(again.frame.data), again.frame.len),
                std::string(reinterpret_cast<const char*>(r.frame.data), r.frame.len));
    } else {
      ASSERT_FALSE(err.empty()) << line;  // every rejection says why
    }
  }
  EXPECT_GT(accepted, 100);  // the mutations do keep some lines valid
  EXPECT_LT(accepted, 20000);
}

}  // namespace
}  // namespace gw::sim::trace

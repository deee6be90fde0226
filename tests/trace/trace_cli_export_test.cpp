// export of several logs: one timeline merged by timestamp, one interface per channel (pcapng
// read back by tshark, ASC channel numbers with their names, read back by python-can), and a
// single one-channel log still written as the classic pcap.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_shell.hpp"

namespace {

using gw::test::run_shell;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

struct Sent {
  long us;
  std::string channel;
};

class TraceCliExport : public ::testing::Test {
 protected:
  // Two lockstep-style logs from t = 0: gw01 every 10 ms from 0, gw02 every 10 ms from 5 ms
  // (and one frame of a third channel, gw03, at 52 ms): concatenated, time would run back
  // from 0.100 s to 0.005 s at the 12th frame.
  void SetUp() override {
    dir_ = ::testing::TempDir() + "gw_cli_export_" + std::to_string(getpid()) + "/";
    ASSERT_EQ(std::system(("mkdir -p " + dir_).c_str()), 0);
    a_ = dir_ + "gw01.log";
    b_ = dir_ + "gw02.log";
    std::ofstream fa(a_), fb(b_);
    char line[96];
    for (int i = 0; i <= 10; ++i) {
      const long ta = i * 10000L, tb = i * 10000L + 5000;
      std::snprintf(line, sizeof line, "(%ld.%06ld) gw01 100#01%02X\n", ta / 1000000, ta % 1000000, i);
      fa << line;
      std::snprintf(line, sizeof line, "(%ld.%06ld) gw02 100#02%02X\n", tb / 1000000, tb % 1000000, i);
      fb << line;
      if (i == 4) fb << "(0.052000) gw03 200#03\n";
    }
    for (int i = 0; i <= 10; ++i) {
      want_.push_back({i * 10000L, "gw01"});
      want_.push_back({i * 10000L + 5000, "gw02"});
      if (i == 4) want_.push_back({52000, "gw03"});
    }
    std::sort(want_.begin(), want_.end(), [](const Sent& x, const Sent& y) { return x.us < y.us; });
  }
  std::string cli() const { return std::string(GW_TRACE_CLI); }
  std::string dir_, a_, b_;
  std::vector<Sent> want_;  // 23 frames in time order
};

TEST_F(TraceCliExport, PcapOfSeveralLogsIsOneTimelineWithAnInterfacePerChannel) {
  int status = 0;
  const std::string pcap = dir_ + "two.pcap";
  run_shell(cli() + " export --pcap " + pcap + " " + a_ + " " + b_ + " 2>&1", status);
  ASSERT_EQ(status, 0);
  // tshark reads it: frame by frame the interface name and the time, in order.
  const std::string out = run_shell("HOME=" + dir_ + " tshark -r " + pcap + " -T fields -e frame.interface_name -e frame.time_epoch "
                                                                      "-e frame.interface_id 2>/dev/null",
                              status);
  ASSERT_EQ(status, 0) << out;
  const auto got = lines(out);
  ASSERT_EQ(got.size(), want_.size()) << out;
  for (std::size_t i = 0; i < got.size(); ++i) {
    std::istringstream row(got[i]);
    std::string name;
    double t = 0;
    int ifc = -1;
    row >> name >> t >> ifc;
    EXPECT_EQ(name, want_[i].channel) << "packet " << i + 1 << ": " << got[i];
    EXPECT_NEAR(t, static_cast<double>(want_[i].us) * 1e-6, 1e-7) << "packet " << i + 1 << ": " << got[i];
    EXPECT_EQ(ifc, want_[i].channel == "gw01" ? 0 : want_[i].channel == "gw02" ? 1 : 2) << got[i];
  }
  // The IDB: LINKTYPE_CAN_SOCKETCAN, so the CAN dissector decodes the ID.
  const std::string ids = run_shell("HOME=" + dir_ + " tshark -r " + pcap + " -T fields -e can.id 2>/dev/null", status);
  EXPECT_EQ(lines(ids).front(), "256") << ids;  // 0x100
}

TEST_F(TraceCliExport, AscOfSeveralLogsNumbersAndNamesEachChannel) {
  int status = 0;
  const std::string asc = run_shell(cli() + " export --asc - " + a_ + " " + b_ + " 2>/dev/null", status);
  ASSERT_EQ(status, 0);
  const auto l = lines(asc);
  ASSERT_GE(l.size(), 3u + 2u + want_.size() + 1u);
  EXPECT_EQ(l[3], "// CAN channel 1: gw01");
  EXPECT_EQ(l[4], "// CAN channel 2: gw02");
  std::size_t frame = 0;
  bool named_third = false;
  for (std::size_t i = 5; i < l.size(); ++i) {
    if (l[i] == "// CAN channel 3: gw03") {
      named_third = true;
      EXPECT_EQ(want_[frame].channel, "gw03");  // named just before its first frame
      continue;
    }
    ASSERT_LT(frame, want_.size());
    char want[32];
    const long us = want_[frame].us;
    std::snprintf(want, sizeof want, "%4ld.%06ld %c ", us / 1000000, us % 1000000, want_[frame].channel.back());
    EXPECT_EQ(l[i].substr(0, 14), std::string(want)) << l[i];
    ++frame;
  }
  EXPECT_TRUE(named_third);
  EXPECT_EQ(frame, want_.size());
  // python-can reads it: the channels (0-based) and times in order.
  const std::string path = dir_ + "two.asc";
  std::ofstream(path) << asc;
  const std::string py = run_shell(std::string(GW_SYSTEM_PYTHON) +
                                 " -c 'import can,sys; print(\" \".join(\"%d:%.3f\" % (m.channel, m.timestamp) for m in "
                                 "can.ASCReader(sys.argv[1], relative_timestamp=True)))' " +
                                 path + " 2>&1",
                             status);
  ASSERT_EQ(status, 0) << py;
  std::string want_py;
  for (const auto& s : want_) {
    char b[32];
    std::snprintf(b, sizeof b, "%s%c:%.3f", want_py.empty() ? "" : " ", s.channel.back() - 1, static_cast<double>(s.us) * 1e-6);
    want_py += b;
  }
  EXPECT_EQ(py, want_py + "\n");
}

TEST_F(TraceCliExport, CsvOfSeveralLogsIsInTimeOrder) {
  int status = 0;
  const std::string csv = dir_ + "two.csv";
  run_shell(cli() + " export --csv " + csv + " " + a_ + " " + b_ + " 2>&1", status);
  ASSERT_EQ(status, 0);
  std::ifstream in(csv);
  std::string header, row;
  std::getline(in, header);
  std::size_t i = 0;
  while (std::getline(in, row)) {
    ASSERT_LT(i, want_.size());
    char want[40];
    std::snprintf(want, sizeof want, "%ld.%06ld,%s,", want_[i].us / 1000000, want_[i].us % 1000000, want_[i].channel.c_str());
    EXPECT_EQ(row.substr(0, std::string(want).size()), want) << row;
    ++i;
  }
  EXPECT_EQ(i, want_.size());
}

TEST_F(TraceCliExport, OneLogOfOneChannelStaysClassicPcapOneLogOfTwoBecomesPcapng) {
  int status = 0;
  const std::string classic = dir_ + "one.pcap";
  run_shell(cli() + " export --pcap " + classic + " " + a_ + " 2>&1", status);
  ASSERT_EQ(status, 0);
  std::ifstream c(classic, std::ios::binary);
  std::array<unsigned char, 4> magic{};
  c.read(reinterpret_cast<char*>(magic.data()), 4);
  EXPECT_EQ(magic, (std::array<unsigned char, 4>{0xD4, 0xC3, 0xB2, 0xA1}));  // pcap, µs, little-endian
  // A log that holds gw02 and gw03: one classic pcap interface cannot tell them apart.
  const std::string ng = dir_ + "mixed.pcap";
  const std::string note = run_shell(cli() + " export --pcap " + ng + " " + b_ + " 2>&1", status);
  ASSERT_EQ(status, 0) << note;
  EXPECT_NE(note.find("holds more than one channel (gw02, gw03): " + ng + " is written as pcapng"), std::string::npos) << note;
  const std::string names = run_shell("HOME=" + dir_ + " tshark -r " + ng + " -T fields -e frame.interface_name 2>/dev/null", status);
  ASSERT_EQ(status, 0) << names;
  EXPECT_EQ(lines(names).size(), 12u);
  EXPECT_EQ(lines(names)[5], "gw03");
  // A malformed line before the second channel shows: reported once, though read in both passes.
  const std::string bad = dir_ + "bad_mixed.log";
  {
    std::ifstream in(b_);
    std::ofstream out(bad);
    std::string l;
    for (int n = 1; std::getline(in, l); ++n) out << (n == 2 ? "(0.015000) gw02 100#ZZ" : l) << "\n";
  }
  const std::string twice = run_shell(cli() + " export --pcap " + dir_ + "bad_mixed.pcap " + bad + " 2>&1", status);
  EXPECT_EQ(status, 1) << twice;
  EXPECT_EQ(twice.find(bad + ":2: "), twice.rfind(bad + ":2: ")) << twice;
  EXPECT_NE(twice.find(bad + ":2: data is not hex"), std::string::npos) << twice;
  EXPECT_NE(twice.find("1 malformed line(s) skipped"), std::string::npos) << twice;
  // From stdin it cannot be read twice: refused, and no partial file is left.
  const std::string piped = dir_ + "piped.pcap";
  const std::string err = run_shell(cli() + " export --pcap " + piped + " - < " + b_ + " 2>&1", status);
  EXPECT_EQ(status, 2) << err;
  EXPECT_NE(err.find("name the output *.pcapng"), std::string::npos) << err;
  EXPECT_NE(access(piped.c_str(), F_OK), 0);
  run_shell(cli() + " export --pcap " + dir_ + "piped.pcapng - < " + b_ + " 2>&1", status);
  EXPECT_EQ(status, 0);
}

}  // namespace

// greenwave-trace end to end on small synthetic logs: stats against GenMsgCycleTime,
// filter's ID syntax, and the errors a user meets first. Export of several logs and the
// command-line errors are in trace_cli_export_test.cpp and trace_cli_errors_test.cpp.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "tests/support/run_shell.hpp"

namespace {

using gw::test::run_shell;

class TraceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    log_ = ::testing::TempDir() + "gw_cli_" + std::to_string(getpid()) + ".log";
    std::ofstream out(log_);
    auto line = [&](long us, const char* frame) {
      char b[96];
      std::snprintf(b, sizeof b, "(%ld.%06ld) gw01 %s\n", 1700000000 + us / 1000000, us % 1000000, frame);
      out << b;
    };
    // VehicleState (0x100, GenMsgCycleTime 10 ms) for 1 s: frame 50 missing, frame 70 2 ms late.
    for (int i = 0; i <= 100; ++i) {
      if (i != 50) line(i * 10000L + (i == 70 ? 2000 : 0), "100#0102030405060708");
      if (i % 10 == 0) line(i * 10000L + 1, "500#0000000000000000");  // EcuStatus, 100 ms
    }
    line(300000, "7AB#01");
    line(600000, "7AB#01");
    out << "(1700000001.500000) gw01 900#00\n";  // line 114: standard ID > 0x7FF
  }
  std::string log_;
};

TEST_F(TraceCli, StatsAgainstTheDbcCycleTimes) {
  int status = 0;
  const std::string out = run_shell(std::string(GW_TRACE_CLI) + " stats " + log_ + " 2>&1", status);
  EXPECT_EQ(status, 1) << out;  // one malformed line
  // 100 frames over 1 s; periods: 98 of 10 ms, one of 20 ms (a missing frame), one of 12
  // and one of 8 ms (the late frame): mean 10.101 ms; maximum deviation 2 ms.
  EXPECT_NE(out.find("100   VehicleState           100    10.1010        10"), std::string::npos) << out;
  EXPECT_NE(out.find("2.0000        1      1      0      0 1700000000.510000  1700000000.702000"), std::string::npos) << out;
  EXPECT_NE(out.find("500   EcuStatus               11   100.0000       100"), std::string::npos) << out;
  EXPECT_NE(out.find("7AB   ?                        2   300.0000         -  (ID not in the DBC, first at 1700000000.300000)"),
            std::string::npos)
      << out;
  // Worst case: 100·135 + 11·135 + 2·65 bits over 1 s at 500 kbit/s = 3.023 %.
  EXPECT_NE(out.find("bus load 3.023 % worst case"), std::string::npos) << out;
  EXPECT_NE(out.find(":114: standard id > 0x7FF"), std::string::npos) << out;
}

// CAN FD frames in the load: an 8-byte classic frame (135 bits) and a 64-byte CAN FD frame
// with BRS (33 bits at 500 kbit/s + 679 at the data rate, tools/busload/frame_bits.hpp) 1 s
// apart: (135 + 33) / 500 000 + 679 / 2 000 000 = 0.0006755 s of bus time per second.
TEST(TraceCliFd, StatsCountsCanFdFramesWithTheBitRateSwitch) {
  const std::string log = ::testing::TempDir() + "gw_cli_fd_" + std::to_string(getpid()) + ".log";
  {
    std::ofstream out(log);
    out << "(1700000000.000000) gw01 100#0102030405060708\n";
    out << "(1700000001.000000) gw01 602##1" << std::string(128, 'A') << "\n";
  }
  int status = 0;
  const std::string out = run_shell(std::string(GW_TRACE_CLI) + " stats " + log + " 2>&1", status);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("bus load 0.068 % worst case"), std::string::npos) << out;
  EXPECT_NE(out.find("1 CAN FD frame(s): counted with the CAN FD worst case in both loads, data phase at 2000000 bit/s"),
            std::string::npos)
      << out;
  // At a 4 Mbit/s data phase: 168 / 500 000 + 679 / 4 000 000 = 0.00050575 s -> 0.051 %.
  const std::string slow = run_shell(std::string(GW_TRACE_CLI) + " stats --data-bitrate 4000000 " + log + " 2>&1", status);
  EXPECT_NE(slow.find("bus load 0.051 % worst case"), std::string::npos) << slow;
}

TEST_F(TraceCli, FilterTakesIdsAsStatsPrintsThem) {
  int status = 0;
  const std::string a = run_shell(std::string(GW_TRACE_CLI) + " filter --id 500 " + log_ + " 2>/dev/null", status);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 11);
  EXPECT_EQ(a.substr(0, 46), "(1700000000.000001) gw01 500#0000000000000000\n");
  EXPECT_EQ(run_shell(std::string(GW_TRACE_CLI) + " filter --id 0x500 " + log_ + " 2>/dev/null", status), a);
  const std::string bad = run_shell(std::string(GW_TRACE_CLI) + " filter --id zz " + log_ + " 2>&1", status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(bad.find("'zz' is not a CAN ID"), std::string::npos) << bad;
}

TEST_F(TraceCli, FoldersAndMissingFilesAreErrors) {
  int status = 0;
  const std::string dir = run_shell(std::string(GW_TRACE_CLI) + " stats " + ::testing::TempDir() + " 2>&1", status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(dir.find("is a directory"), std::string::npos) << dir;
  const std::string missing = run_shell(std::string(GW_TRACE_CLI) + " decode /nonexistent.log 2>&1", status);
  EXPECT_EQ(status, 2);
  EXPECT_NE(missing.find("/nonexistent.log: cannot open"), std::string::npos) << missing;
  const std::string empty = ::testing::TempDir() + "gw_cli_empty.log";
  std::ofstream(empty).close();
  run_shell(std::string(GW_TRACE_CLI) + " stats " + empty + " 2>&1", status);
  EXPECT_EQ(status, 1);  // no frames is not a clean result
}

TEST_F(TraceCli, CsvAndPcapExport) {
  int status = 0;
  const std::string csv = log_ + ".csv";
  run_shell(std::string(GW_TRACE_CLI) + " export --csv " + csv + " " + log_ + " 2>/dev/null", status);
  std::ifstream in(csv);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "timestamp,iface,id,extended,rtr,fd,brs,esi,len,data");
  EXPECT_EQ(first, "1700000000.000000,gw01,0x100,0,0,0,0,0,8,0102030405060708");
  const std::string pcap = log_ + ".pcap";
  run_shell(std::string(GW_TRACE_CLI) + " export --pcap " + pcap + " " + log_ + " 2>/dev/null", status);
  std::ifstream p(pcap, std::ios::binary | std::ios::ate);
  EXPECT_EQ(static_cast<long>(p.tellg()), 24 + 113 * 32);  // 113 classic frames, 16 + 16 bytes each
}

// Early and duplicate frames against the DBC cycle (docs/trace_inspection.md, stats): a
// SpeedCommand (10 ms) sent twice, 1 µs apart, with the same bytes (a duplicate), and EcuStatus
// (100 ms) sent again 10 ms after each regular frame with the same bytes (early: re-sent, well
// outside the 1 ms duplicate window), a 47.9 ms mean period.
TEST(TraceCliStats, EarlyAndDuplicateFramesAreCounted) {
  const std::string log = ::testing::TempDir() + "gw_cli_early_" + std::to_string(getpid()) + ".log";
  {
    std::ofstream out(log);
    char b[96];
    for (int i = 0; i <= 100; ++i) {
      const long us = i * 10000L;
      std::snprintf(b, sizeof b, "(%ld.%06ld) gw01 200#%02X00000000000000\n", us / 1000000, us % 1000000, i % 256);
      out << b;
      if (i == 40) {  // the same frame again, 1 µs later
        std::snprintf(b, sizeof b, "(%ld.%06ld) gw01 200#%02X00000000000000\n", (us + 1) / 1000000, (us + 1) % 1000000, i);
        out << b;
      }
      if (i % 10 == 0 && i < 100) {
        std::snprintf(b, sizeof b, "(%ld.%06ld) gw01 500#0100000000000000\n", (us + 2) / 1000000, (us + 2) % 1000000);
        out << b;
        std::snprintf(b, sizeof b, "(%ld.%06ld) gw01 500#0100000000000000\n", (us + 10002) / 1000000, (us + 10002) % 1000000);
        out << b;
      }
    }
  }
  int status = 0;
  const std::string out = run_shell(std::string(GW_TRACE_CLI) + " stats " + log + " 2>&1", status);
  EXPECT_EQ(status, 0) << out;
  // SpeedCommand: periods 99 x 10 ms, 1 µs (the duplicate), 9.999 ms: mean 9.9010 ms, standard
  // deviation 0.9949 ms, maxdev 9.999 ms, one duplicate.
  EXPECT_NE(out.find("200   SpeedCommand           102     9.9010        10     0.9949     9.9990        0      0      0      1 -                  -                  -                  0.400001"),
            std::string::npos)
      << out;
  // EcuStatus: 20 frames, 19 periods of 10 ms and 90 ms in turn (mean 47.8947 ms): the ten 10 ms
  // ones early; maxdev |10 - 100| = 90 ms.
  EXPECT_NE(out.find("500   EcuStatus               20    47.8947       100    41.0391    90.0000"), std::string::npos) << out;
  EXPECT_NE(out.find("0      0     10      0 -                  -                  0.010002           -"), std::string::npos) << out;
  // --early-fraction 0.05: a 10 ms period is no longer early; the 1 µs duplicate still is one.
  const std::string narrow = run_shell(std::string(GW_TRACE_CLI) + " stats --early-fraction 0.05 " + log + " 2>&1", status);
  EXPECT_NE(narrow.find("0      0      0      0 -                  -                  -                  -\n"), std::string::npos) << narrow;
  EXPECT_NE(narrow.find("0      0      0      1 -                  -                  -                  0.400001"), std::string::npos) << narrow;
  // --duplicate-window-ms 20: EcuStatus's repeat 10 ms later now counts as a duplicate.
  const std::string wide = run_shell(std::string(GW_TRACE_CLI) + " stats --duplicate-window-ms 20 " + log + " 2>&1", status);
  EXPECT_NE(wide.find("0      0      0     10 -                  -                  -                  0.010002\n"), std::string::npos) << wide;
}

}  // namespace

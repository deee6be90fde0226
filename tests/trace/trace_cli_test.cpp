// greenwave-trace end to end on a small log with one bad line.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace {

std::string run(const std::string& cmd, int& status) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (p != nullptr && std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  status = p != nullptr ? WEXITSTATUS(pclose(p)) : -1;
  return out;
}

class TraceCli : public ::testing::Test {
 protected:
  void SetUp() override {
    log_ = ::testing::TempDir() + "gw_cli_" + std::to_string(getpid()) + ".log";
    std::ofstream out(log_);
    // 0x100 every 10 ms for 1 s (101 frames, 8 bytes), 0x200 every 100 ms (11 frames, 2 bytes).
    for (int i = 0; i <= 100; ++i) {
      char line[96];
      const int sec = 1700000000 + i * 10000 / 1000000;
      const int usec = i * 10000 % 1000000;
      std::snprintf(line, sizeof line, "(%d.%06d) vcan0 100#0102030405060708\n", sec, usec);
      out << line;
      if (i % 10 == 0) {
        std::snprintf(line, sizeof line, "(%d.%06d) vcan0 200#ABCD\n", sec, usec);
        out << line;
      }
    }
    out << "(1700000001.500000) vcan0 900#00\n";  // bad: standard id > 0x7FF
  }
  std::string log_;
};

TEST_F(TraceCli, StatsReportsRatesAndCanbusloadLoad) {
  int status = 0;
  const std::string out = run(std::string(GW_TRACE_CLI) + " stats " + log_ + " 2>&1", status);
  EXPECT_EQ(status, 1) << out;  // one malformed line
  // Over the trace's 1 s: 0x100 101 frames = 101 Hz, 101·135 / 500000 = 2.727 %; 0x200
  // 11 frames, 11·(55 + 20) / 500000 = 0.165 %; total 2.892 %.
  EXPECT_NE(out.find("100               101     101.00      2.727"), std::string::npos) << out;
  EXPECT_NE(out.find("200                11      11.00      0.165"), std::string::npos) << out;
  EXPECT_NE(out.find("worst-case bus load 2.892 % at 500000 bit/s"), std::string::npos) << out;
  EXPECT_NE(out.find("line 113: standard id > 0x7FF"), std::string::npos) << out;
}

TEST_F(TraceCli, FilterAndCsvExport) {
  int status = 0;
  const std::string out = run(std::string(GW_TRACE_CLI) + " filter --id 0x200 " + log_ + " 2>/dev/null", status);
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 11);
  EXPECT_EQ(out.substr(0, 40), "(1700000000.000000) vcan0 200#ABCD\n(1700");
  const std::string csv = log_ + ".csv";
  run(std::string(GW_TRACE_CLI) + " export --csv " + csv + " " + log_ + " 2>/dev/null", status);
  std::ifstream in(csv);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "timestamp,iface,id,extended,rtr,fd,brs,esi,len,data");
  EXPECT_EQ(first, "1700000000.000000,vcan0,0x100,0,0,0,0,0,8,0102030405060708");
  const std::string pcap = log_ + ".pcap";
  run(std::string(GW_TRACE_CLI) + " export --pcap " + pcap + " " + log_ + " 2>/dev/null", status);
  std::ifstream p(pcap, std::ios::binary | std::ios::ate);
  EXPECT_EQ(static_cast<long>(p.tellg()), 24 + 112 * 32);  // 112 classic frames, 16 + 16 bytes each
}

}  // namespace

// Writer/reader round trip, signal flush, pcap bytes, bus load, and interop with can-utils
// log2asc and python-can's LogReader (both through the files greenwave writes).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "hal/can_status.hpp"
#include "sim_host/trace/bus_load.hpp"
#include "sim_host/trace/candump_reader.hpp"
#include "sim_host/trace/candump_writer.hpp"
#include "sim_host/trace/pcap_writer.hpp"

namespace gw::sim::trace {
namespace {

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "gw_trace_" + std::to_string(getpid()) + "_" + name;
}

std::string squeeze(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == ' ' && !out.empty() && (out.back() == ' ' || out.back() == '\n')) continue;
    out += c;
  }
  return out;
}

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  pclose(p);
  return out;
}

// A sample of every frame kind greenwave can record.
std::vector<hal::CanFrame> sample_frames() {
  std::vector<hal::CanFrame> v;
  hal::CanFrame f;
  f.id = 0x123;
  f.len = 4;
  f.data[0] = 0xDE; f.data[1] = 0xAD; f.data[2] = 0xBE; f.data[3] = 0xEF;
  v.push_back(f);
  f = {};
  f.id = 0x12345678;
  f.extended = true;
  f.len = 8;
  for (std::uint8_t i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(0x10 * i + i);
  v.push_back(f);
  f = {};
  f.id = 0x321;
  f.rtr = true;
  f.len = 3;
  v.push_back(f);
  f = {};
  f.id = 0x010;  // empty data frame
  v.push_back(f);
  f = {};
  f.id = 0x7FF;
  f.fd = true;
  f.fd_flags = hal::kCanFdBrs;
  f.len = 16;
  for (std::uint8_t i = 0; i < 16; ++i) f.data[i] = static_cast<std::uint8_t>(0xF0 - i);
  v.push_back(f);
  f = {};
  f.id = 0x1F;
  f.extended = true;
  f.fd = true;
  f.fd_flags = hal::kCanFdEsi;
  f.len = 64;
  for (std::uint8_t i = 0; i < 64; ++i) f.data[i] = i;
  v.push_back(f);
  return v;
}

std::string write_sample(const std::string& name) {
  const std::string path = temp_path(name);
  CandumpWriter w(path, "vcan0");
  EXPECT_TRUE(w.ok()) << w.error();
  const auto frames = sample_frames();
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_TRUE(w.record(1700000000000000ULL + i * 10000ULL, frames[i]));
  hal::CanFrame bad;
  bad.id = 0x800;  // not recorded, counted
  EXPECT_FALSE(w.record(0, bad));
  EXPECT_EQ(w.rejected(), 1U);
  EXPECT_TRUE(w.close());
  return path;
}

TEST(TraceIo, WriterReaderRoundTrip) {
  const std::string path = write_sample("roundtrip.log");
  std::ifstream in(path);
  CandumpReader reader(in);
  CandumpRecord rec;
  const auto frames = sample_frames();
  std::size_t i = 0;
  while (reader.next(rec)) {
    ASSERT_LT(i, frames.size());
    const auto& f = frames[i];
    EXPECT_EQ(rec.timestamp_us, 1700000000000000ULL + i * 10000ULL);
    EXPECT_EQ(rec.frame.id, f.id);
    EXPECT_EQ(rec.frame.extended, f.extended);
    EXPECT_EQ(rec.frame.rtr, f.rtr);
    EXPECT_EQ(rec.frame.fd, f.fd);
    EXPECT_EQ(rec.frame.fd_flags, f.fd_flags);
    EXPECT_EQ(rec.frame.len, f.len);
    if (!f.rtr) {
      EXPECT_EQ(std::memcmp(rec.frame.data, f.data, f.len), 0);
    }
    ++i;
  }
  EXPECT_EQ(i, frames.size());
  EXPECT_EQ(reader.malformed(), 0U);
}

TEST(TraceIo, SignalFlushesWhatWasRecorded) {
  const std::string path = temp_path("signal.log");
  const pid_t pid = fork();
  if (pid == 0) {
    install_trace_flush_on_signals();
    auto* w = new CandumpWriter(path, "vcan0");  // never closed: only the handler can save it
    hal::CanFrame f;
    f.id = 0x42;
    for (int i = 0; i < 1000; ++i) w->record(static_cast<std::uint64_t>(i), f);
    raise(SIGTERM);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  std::ifstream in(path);
  CandumpReader reader(in);
  CandumpRecord rec;
  int n = 0;
  while (reader.next(rec)) ++n;
  EXPECT_EQ(n, 1000);  // 1000 × 23-byte lines < 64 KiB: all still buffered when the signal hit
}

TEST(TraceIo, PcapBytesFollowLinktypeCanSocketcan) {
  const std::string path = temp_path("t.pcap");
  PcapWriter w(path);
  ASSERT_TRUE(w.ok()) << w.error();
  const auto frames = sample_frames();
  ASSERT_TRUE(w.write(1700000000123456ULL, frames[1]));  // extended classic
  ASSERT_TRUE(w.write(1700000000223456ULL, frames[4]));  // FD, BRS
  ASSERT_TRUE(w.close());
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // 24 global + (16 + 16) classic + (16 + 72) FD = 144 bytes.
  ASSERT_EQ(b.size(), 144U);
  EXPECT_EQ(b[0], 0xD4);  // a1b2c3d4 little-endian
  EXPECT_EQ(b[20], 227);  // LINKTYPE_CAN_SOCKETCAN
  // Record header: ts_sec 1700000000 = 0x6553F100 LE, ts_usec 123456 = 0x0001E240 LE, len 16.
  const std::uint8_t rec1[] = {0x00, 0xF1, 0x53, 0x65, 0x40, 0xE2, 0x01, 0x00, 16, 0, 0, 0, 16, 0, 0, 0};
  for (int i = 0; i < 16; ++i) EXPECT_EQ(b[24 + i], rec1[i]) << i;
  // Packet: 0x12345678 | EFF = 0x92345678 big-endian, len 8, flags 0, reserved 0 0, data.
  const std::uint8_t pkt1[] = {0x92, 0x34, 0x56, 0x78, 8, 0, 0, 0, 0x00, 0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77};
  for (int i = 0; i < 16; ++i) EXPECT_EQ(b[40 + i], pkt1[i]) << i;
  // FD packet at 56 + 16: ID 0x7FF, len 16, flags FDF|BRS = 0x05, data F0 EF ...
  EXPECT_EQ(b[56 + 8], 72);
  const std::size_t p2 = 56 + 16;
  EXPECT_EQ(b[p2 + 2], 0x07);
  EXPECT_EQ(b[p2 + 3], 0xFF);
  EXPECT_EQ(b[p2 + 4], 16);
  EXPECT_EQ(b[p2 + 5], 0x05);
  EXPECT_EQ(b[p2 + 8], 0xF0);
  EXPECT_EQ(b[p2 + 23], 0xE1);
  EXPECT_EQ(b[p2 + 24], 0x00);  // padding to 64
}

TEST(TraceIo, BusLoadUsesCanbusloadWorstCase) {
  BusLoad load;
  hal::CanFrame f;
  f.id = 0x100;
  f.len = 8;
  // 101 frames 10 ms apart: 1.0 s; each 55 + 10·8 = 135 bits; 101·135 / 500000 = 2.727 %.
  for (int i = 0; i <= 100; ++i) load.add(static_cast<std::uint64_t>(i) * 10000ULL, f);
  EXPECT_EQ(worst_case_bits(f), 135U);
  EXPECT_NEAR(load.load(500000.0), 101.0 * 135.0 / 500000.0, 1e-12);
  f.extended = true;
  f.len = 0;
  EXPECT_EQ(worst_case_bits(f), 80U);
  EXPECT_EQ(load.per_id().at({false, 0x100}).frames, 101U);
}

TEST(TraceInterop, Log2AscReadsEveryFrame) {
  if (access("/usr/bin/log2asc", X_OK) != 0) GTEST_SKIP() << "can-utils log2asc not installed";
  const std::string path = write_sample("log2asc.log");
  const std::string asc = squeeze(run("/usr/bin/log2asc -I " + path + " vcan0"));
  // Expected lines (can-utils 2020.11 log2asc; times relative to the first frame; runs of
  // spaces squeezed). FD: BRS ESI DLC(hex) len data.
  const char* want[] = {
      "0.000000 1 123 Rx d 4 DE AD BE EF\n",
      "0.010000 1 12345678x Rx d 8 00 11 22 33 44 55 66 77\n",
      "0.020000 1 321 Rx r 3\n",
      "0.030000 1 10 Rx d 0\n",
      "0.040000 CANFD 1 Rx 7FF 1 0 a 16 F0 EF EE ED EC EB EA E9 E8 E7 E6 E5 E4 E3 E2 E1 ",
      "0.050000 CANFD 1 Rx 1Fx 0 1 f 64 00 01 02 03 04 05 06 07 08 09 0A 0B 0C 0D 0E 0F 10 11 12 13 14 15 16 17 18 "
      "19 1A 1B 1C 1D 1E 1F 20 21 22 23 24 25 26 27 28 29 2A 2B 2C 2D 2E 2F 30 31 32 33 34 35 36 37 38 39 3A 3B 3C 3D "
      "3E 3F ",
  };
  for (const char* w : want) EXPECT_NE(asc.find(w), std::string::npos) << w << "\nin:\n" << asc;
}

TEST(TraceInterop, PythonCanLogReaderReadsEveryFrame) {
  if (access(GW_SYSTEM_PYTHON, X_OK) != 0 || run(std::string(GW_SYSTEM_PYTHON) + " -c 'import can' 2>&1") != "") {
    GTEST_SKIP() << "python-can not available for " << GW_SYSTEM_PYTHON;
  }
  const std::string path = write_sample("pycan.log");
  const std::string script =
      "import can\n"
      "for m in can.LogReader('" + path + "'):\n"
      "    print('%.6f %s %X %d %d %d %d %d %d %s' % (m.timestamp, m.channel, m.arbitration_id, m.is_extended_id,\n"
      "          m.is_remote_frame, m.is_fd, m.bitrate_switch, m.error_state_indicator, m.dlc, m.data.hex().upper()))\n";
  const std::string out = run(std::string(GW_SYSTEM_PYTHON) + " -c \"" + script + "\" 2>&1");
  std::string want;
  for (const auto& [i, f] : [] {
         std::vector<std::pair<std::size_t, hal::CanFrame>> v;
         const auto fr = sample_frames();
         for (std::size_t k = 0; k < fr.size(); ++k) v.emplace_back(k, fr[k]);
         return v;
       }()) {
    char line[256];
    std::string data;
    for (int k = 0; k < (f.rtr ? 0 : f.len); ++k) {
      char h[3];
      std::snprintf(h, sizeof h, "%02X", f.data[k]);
      data += h;
    }
    std::snprintf(line, sizeof line, "1700000000.%06zu vcan0 %X %d %d %d %d %d %d %s\n", i * 10000, f.id, f.extended,
                  f.rtr, f.fd, (f.fd_flags & 1) != 0, (f.fd_flags & 2) != 0, f.len, data.c_str());
    want += line;
  }
  EXPECT_EQ(out, want);
}

}  // namespace
}  // namespace gw::sim::trace

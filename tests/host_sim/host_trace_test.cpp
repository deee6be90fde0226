// HostTrace: the writer thread writes every recorded frame, in each channel's order, as the
// candump line CandumpWriter formats, through ring wrap-arounds and a host that outruns it;
// frames of every kind and length (classic, RTR, extended, FD up to 64 bytes with BRS/ESI),
// whose records span one to three ring slots, also across the ring's end.
#include "sim_host/host_sim/host_trace.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sim_host/trace/candump_format.hpp"

namespace gw::sim {
namespace {

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

hal::CanFrame frame(std::uint32_t id, std::uint32_t n) {
  hal::CanFrame f;
  f.id = id;
  f.len = 4;
  for (int b = 0; b < 4; ++b) f.data[b] = static_cast<std::uint8_t>(n >> (8 * b));
  return f;
}

TEST(HostTrace, EveryFrameInChannelOrderThroughRingWraps) {
  const auto dir = std::filesystem::temp_directory_path() / ("gw_host_trace_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<std::string> paths{(dir / "a.log").string(), (dir / "b.log").string()};
  // More than two rings' worth, so the host waits for the writer at least once.
  const std::uint32_t n = static_cast<std::uint32_t>(HostTrace::kRingRecords) * 2 + 1234;
  {
    HostTrace t(paths, {"gw01", "gw02"});
    ASSERT_FALSE(t.failed());
    for (std::uint32_t i = 0; i < n; ++i) t.record(i % 2, 1'000'000ULL + i, frame(0x100 + (i % 2), i));
    t.finish();
    EXPECT_FALSE(t.failed()) << t.error();
  }
  for (std::size_t k = 0; k < 2; ++k) {
    const auto lines = lines_of(paths[k]);
    ASSERT_EQ(lines.size(), (n + 1 - k) / 2) << paths[k];
    for (std::uint32_t j = 0; j < lines.size(); ++j) {
      const std::uint32_t i = 2 * j + static_cast<std::uint32_t>(k);
      ASSERT_EQ(lines[j], trace::format_candump_line(1'000'000ULL + i, k == 0 ? "gw01" : "gw02", frame(0x100 + (i % 2), i)))
          << paths[k] << ":" << j + 1;
    }
  }
  std::filesystem::remove_all(dir);
}

// Frame i of the mixed test: the length, flags and payload cycle through every FD length
// (the FD lengths up to 64 bytes: one, two and three records) and the classic kinds.
hal::CanFrame mixed(std::uint32_t i) {
  hal::CanFrame f;
  const std::uint32_t kind = i % 5;
  f.extended = kind == 1 || kind == 4;
  f.id = f.extended ? (0x1ABC000 + i) & 0x1FFFFFFF : 0x100 + i % 0x600;
  if (kind == 2) {
    f.rtr = true;
    f.len = static_cast<std::uint8_t>(i % 9);
    return f;
  }
  if (kind >= 3) {
    static constexpr std::uint8_t kFdLens[] = {0, 1, 8, 12, 16, 20, 24, 32, 48, 64, 5, 64};
    f.fd = true;
    f.fd_flags = static_cast<std::uint8_t>(i % 4);
    f.len = kFdLens[i % 12];
  } else {
    f.len = static_cast<std::uint8_t>(i % 9);
  }
  for (std::size_t b = 0; b < f.len && b < sizeof f.data; ++b) f.data[b] = static_cast<std::uint8_t>(i * 7 + b * 13);
  return f;
}

TEST(HostTrace, FramesOfEveryKindAndLengthComeOutAsRecorded) {
  const auto dir = std::filesystem::temp_directory_path() / ("gw_host_trace_mixed_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<std::string> paths{(dir / "a.log").string(), (dir / "b.log").string(), (dir / "c.log").string()};
  const std::uint32_t n = static_cast<std::uint32_t>(HostTrace::kRingRecords) + 777;  // wraps, at every offset
  {
    HostTrace t(paths, {"gw01", "gw02", "gw03"});
    ASSERT_FALSE(t.failed());
    for (std::uint32_t i = 0; i < n; ++i) t.record(i % 3, 5'000ULL + i, mixed(i));
    t.finish();
    EXPECT_FALSE(t.failed()) << t.error();
  }
  for (std::size_t k = 0; k < 3; ++k) {
    const auto lines = lines_of(paths[k]);
    ASSERT_EQ(lines.size(), (n + 2 - k) / 3) << paths[k];
    for (std::uint32_t j = 0; j < lines.size(); ++j) {
      const std::uint32_t i = 3 * j + static_cast<std::uint32_t>(k);
      const std::string iface = "gw0" + std::to_string(k + 1);
      ASSERT_EQ(lines[j], trace::format_candump_line(5'000ULL + i, iface, mixed(i))) << paths[k] << ":" << j + 1;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(HostTrace, AFileThatCannotBeOpenedIsNamed) {
  HostTrace t({"/nonexistent-dir/x.log"}, {"gw01"});
  EXPECT_TRUE(t.failed());
  EXPECT_NE(t.error().find("/nonexistent-dir/x.log"), std::string::npos) << t.error();
  t.record(0, 1, frame(0x100, 1));  // ignored, not a crash
  t.finish();
}

}  // namespace
}  // namespace gw::sim

// HostTrace: the writer thread writes every recorded frame, in each channel's order, as the
// candump line CandumpWriter formats, through ring wrap-arounds and a host that outruns it.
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

TEST(HostTrace, AFileThatCannotBeOpenedIsNamed) {
  HostTrace t({"/nonexistent-dir/x.log"}, {"gw01"});
  EXPECT_TRUE(t.failed());
  EXPECT_NE(t.error().find("/nonexistent-dir/x.log"), std::string::npos) << t.error();
  t.record(0, 1, frame(0x100, 1));  // ignored, not a crash
  t.finish();
}

}  // namespace
}  // namespace gw::sim

// Painted task stacks (sim_host/ecu_main/task_stacks.hpp): a shallow body leaves the paint
// almost untouched, a deliberately deep call chain raises the high-water mark above a
// threshold, and an EcuNode run through the stacks gets a mark for each of its tasks.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>

#include "firmware/ecu_node/ecu_node.hpp"
#include "hal/posix/posix_clock.hpp"
#include "sim_host/ecu_main/task_stacks.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/ecu_node/test_host.hpp"

namespace gw::sim {
namespace {

alignas(64) std::uint8_t g_stacks[gw::fw::kTaskCount][kPhysicalStackBytes];
alignas(64) std::uint8_t g_stacks2[gw::fw::kTaskCount][kPhysicalStackBytes];

volatile std::uint8_t g_sum = 0;

// A call chain kDepth deep, each frame with a 1 KiB local array that is written (so the
// frame really is on the stack): ≥ kDepth KiB of stack. A chain of distinct functions, not
// recursion.
template <int N>
__attribute__((noinline)) void deep_chain(std::uint8_t seed) {
  volatile std::uint8_t frame[1024];
  for (std::size_t k = 0; k < sizeof(frame); k += 64) frame[k] = static_cast<std::uint8_t>(seed + k);
  deep_chain<N - 1>(frame[64]);
  g_sum = static_cast<std::uint8_t>(g_sum + frame[128]);
}
template <>
__attribute__((noinline)) void deep_chain<0>(std::uint8_t seed) {
  g_sum = static_cast<std::uint8_t>(g_sum + seed);
}

constexpr int kDepth = 40;

TEST(TaskStacks, DeepCallChainRaisesTheHighWaterMark) {
  FcontextTaskStacks st(g_stacks);
  for (std::size_t k = 0; k < gw::fw::kTaskCount; ++k) EXPECT_EQ(st.high_water(k), 0U);
  int shallow_ran = 0;
  st.run(0, [](void* p) { ++*static_cast<int*>(p); }, &shallow_ran);
  EXPECT_EQ(shallow_ran, 1);
  const std::size_t shallow = st.high_water(0);
  std::printf("shallow body: %zu B\n", shallow);
  EXPECT_GT(shallow, 0U);
  EXPECT_LT(shallow, 16U * 1024U);  // (an ASan build uses more per frame)
  st.run(1, [](void*) { deep_chain<kDepth>(1); }, nullptr);
  const std::size_t deep = st.high_water(1);
  std::printf("deep chain (%d frames of 1 KiB): %zu B\n", kDepth, deep);
  EXPECT_GE(deep, static_cast<std::size_t>(kDepth) * 1024U);
  EXPECT_LT(deep, kPhysicalStackBytes);
  EXPECT_EQ(st.high_water(0), shallow);  // task 0's stack untouched by task 1
  EXPECT_EQ(st.high_water(2), 0U);
  EXPECT_EQ(st.runs(1), 1U);
}

TEST(TaskStacks, EveryEcuTaskRunsOnItsOwnStack) {
  const char* src = std::getenv("GREENWAVE_SOURCE_DIR");
  const auto scen = load_scenario(std::string(src != nullptr ? src : ".") + "/tests/ecu_node/short_route.toml");
  const auto cal = make_ecu_calibration(scen, 0);
  hal::PosixClock clock;
  gw::fw::test::TestChannel ch("task_stacks_test");
  FcontextTaskStacks st(g_stacks2);
  gw::fw::EcuNodeOptions opt;
  opt.stacks = &st;
  auto node = std::make_unique<gw::fw::EcuNode>();
  node->init(cal, ch.ecu_port(), ch.ecu_clock(), opt);
  std::uint32_t h = 0;
  for (; h < 2000 && !node->ready(); ++h) {
    ch.state(cal.s0_m, 0, 0);
    ch.sync(h, dbc::SimSyncCommand::hold);
    ASSERT_EQ(node->service(), 1);
    (void)ch.drain();
  }
  ASSERT_TRUE(node->ready());
  for (std::uint32_t n = 0; n < 50; ++n) {
    ch.state(cal.s0_m, 0, 0);
    ch.sync(n, dbc::SimSyncCommand::run);
    ASSERT_EQ(node->service(), 1);
    (void)ch.drain();
  }
  EXPECT_EQ(st.runs(0), 50U);                 // control: every Run tick
  EXPECT_EQ(st.runs(1), h + 5U);              // planning: every Hold tick, every 10th Run tick
  EXPECT_EQ(st.runs(2), h + 50U);             // the DP slice loop: every tick
  for (std::size_t k = 0; k < gw::fw::kTaskCount; ++k) {
    std::printf("%s: stack high-water mark %zu B (budget %u B)\n", gw::fw::kTaskTable[k].name, st.high_water(k),
                gw::fw::kTaskTable[k].stack_bytes);
    EXPECT_GT(st.high_water(k), 0U);
  }
  EXPECT_EQ(node->task_stats(gw::fw::TaskId::control).count, 50U);
}

}  // namespace
}  // namespace gw::sim

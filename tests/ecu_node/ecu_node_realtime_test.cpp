// EcuNode in real-time mode on a fake clock: a host tick overdue by more than one period is
// the host-sync overrun the ECU reports (EcuNodeCounters::sync_late + one control deadline
// miss, EcuStatus.DeadlineMisses); one stale release (phase jitter) is not.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "firmware/ecu_node/ecu_node.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/ecu_node/test_host.hpp"

namespace gw::fw {
namespace {

class FakeClock final : public hal::Clock {
 public:
  bool free_running() const override { return running; }
  bool running = true;  // real time (free-running) or lockstep (stepped)
  std::uint64_t now_ns() const override { return now; }
  bool sleep_until_ns(std::uint64_t t) override {
    if (t > now) now = t;
    return true;
  }
  std::uint64_t monotonic_raw_ns() const override { return now; }
  std::uint64_t thread_cpu_time_ns() const override { return now; }
  std::uint64_t now = 0;
};

std::string scenario_path() {
  const char* src = std::getenv("GREENWAVE_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/tests/ecu_node/short_route.toml";
}

constexpr std::uint64_t kT = 10'000'000;  // 10 ms release period [ns]

TEST(EcuNodeRealtime, HostTickOverdueByMoreThanAPeriodIsOneDeadlineMiss) {
  const gw::sim::Scenario scen = gw::sim::load_scenario(scenario_path());
  test::TestChannel ch("rt_sync_late");
  FakeClock clk;
  static EcuNode node;  // ≈ 945 KB: static, as in the ECU image
  EcuNodeOptions opt;
  node.init(gw::sim::make_ecu_calibration(scen, 1), *ch.node, clk, opt);
  std::uint64_t release = 0;
  std::uint64_t index = 0;
  auto release_once = [&]() {
    clk.now = release;  // released exactly on time; no time passes in the tick
    EXPECT_EQ(node.service_release(hal::Release{index++, release}), 1);
    (void)ch.drain();
    release += kT;
  };
  auto run_tick = [&](std::uint32_t tick) {
    ch.state(0.0, 0.0, 0.0);
    ch.radar(false, 0.0, 0.0);
    ch.sync(tick, dbc::SimSyncCommand::run);
    release_once();
  };
  for (std::uint32_t k = 0; k < 3; ++k) run_tick(k);
  EXPECT_EQ(node.counters().sync_late, 0U);
  // One release without a new tick (host/ECU phase jitter): not yet late.
  release_once();
  run_tick(3);
  EXPECT_EQ(node.counters().sync_late, 0U);
  EXPECT_EQ(node.task_stats(TaskId::control).deadline_misses, 0U);
  // The host holds tick 4 back by 60 ms: 6 stale releases in a row → ONE episode, counted at
  // the 2nd (kLateSyncReleases = 2).
  for (int i = 0; i < 6; ++i) release_once();
  EXPECT_EQ(node.counters().sync_late, 1U);
  EXPECT_EQ(node.task_stats(TaskId::control).deadline_misses, 1U);
  // The host catches up: only its latest tick (9) is seen; 4 → 9 is a tick gap.
  run_tick(9);
  EXPECT_EQ(node.counters().tick_gaps, 1U);
  run_tick(10);
  EXPECT_EQ(node.counters().sync_late, 1U);
  EXPECT_EQ(node.task_stats(TaskId::control).deadline_misses, 1U);
  // In Hold (planning phase) no deadline is armed: stale Hold releases count nothing.
  ch.sync(11, dbc::SimSyncCommand::hold);
  for (int i = 0; i < 5; ++i) release_once();
  EXPECT_EQ(node.counters().sync_late, 1U);
}

}  // namespace
}  // namespace gw::fw

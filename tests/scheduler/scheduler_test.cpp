// Scheduler: task table release pattern, exec-time statistics, overruns, deadline misses and
// release jitter, all on an injected fake clock (no OS, no wall time asserted).
#include <gtest/gtest.h>

#include <cstdint>

#include "firmware/scheduler/scheduler.hpp"
#include "firmware/scheduler/task_table.hpp"

namespace gw::fw {
namespace {

class FakeClock final : public hal::Clock {
 public:
  bool free_running() const override { return running; }
  bool running = true;  // real time (free-running) or lockstep (stepped)
  std::uint64_t now_ns() const override { return now; }
  bool sleep_until_ns(std::uint64_t deadline_ns) override {
    if (deadline_ns > now) now = deadline_ns;
    return true;
  }
  std::uint64_t monotonic_raw_ns() const override { return raw; }
  std::uint64_t thread_cpu_time_ns() const override { return raw; }
  // Advances both clocks (exec time passes on the scheduler base too).
  void spend(std::uint64_t ns) {
    now += ns;
    raw += ns;
  }
  std::uint64_t now = 0;
  std::uint64_t raw = 1'000'000'000;  // a different epoch: raw and now are never mixed
};

TEST(TaskTable, PeriodsBudgetsAndOrder) {
  EXPECT_EQ(task_spec(TaskId::control).period_us, 10'000U);
  EXPECT_EQ(task_spec(TaskId::planning).period_us, 100'000U);
  EXPECT_EQ(period_ticks(task_spec(TaskId::planning)), 10U);
  EXPECT_STREQ(to_string(TaskId::dp_slice), "dp_slice");
  // control 2000 + planning 3000 + 5 slices × 600 = 8000 µs < 10 000 µs
  EXPECT_TRUE(task_table_ok());
  EXPECT_EQ(task_spec(TaskId::dp_slice).work_units * task_spec(TaskId::dp_slice).max_slices, 100);
  EXPECT_GT(task_spec(TaskId::control).priority, task_spec(TaskId::planning).priority);
  EXPECT_GT(task_spec(TaskId::planning).priority, task_spec(TaskId::dp_slice).priority);
}

TEST(TaskTable, ReleasePatternOver25Ticks) {
  int control = 0, planning = 0;
  for (std::uint64_t n = 0; n < 25; ++n) {
    control += released_at(task_spec(TaskId::control), n) ? 1 : 0;
    planning += released_at(task_spec(TaskId::planning), n) ? 1 : 0;
  }
  EXPECT_EQ(control, 25);
  EXPECT_EQ(planning, 3);  // ticks 0, 10, 20
  EXPECT_TRUE(released_at(task_spec(TaskId::planning), 20));
  EXPECT_FALSE(released_at(task_spec(TaskId::planning), 21));
}

TEST(Scheduler, ExecStatsMinMaxMeanAndOverruns) {
  FakeClock clk;
  Scheduler s;
  clk.running = false;
  s.init(clk);
  const std::uint64_t exec_us[] = {500, 1500, 2500, 1000};  // budget 2000 µs: one overrun
  for (std::uint64_t n = 0; n < 4; ++n) {
    s.on_release(n, clk.now);
    auto sp = s.begin(TaskId::control);
    clk.spend(exec_us[n] * 1000);
    EXPECT_EQ(s.end(sp), exec_us[n] * 1000);
  }
  const TaskStats& t = s.stats(TaskId::control);
  EXPECT_EQ(t.count, 4U);
  EXPECT_EQ(t.min_ns, 500'000U);
  EXPECT_EQ(t.max_ns, 2'500'000U);
  EXPECT_EQ(t.last_ns, 1'000'000U);
  EXPECT_EQ(t.mean_ns(), 1'375'000U);  // (500+1500+2500+1000)/4 = 1375 µs
  EXPECT_EQ(t.overruns, 1U);
  EXPECT_EQ(t.deadline_misses, 0U);  // lockstep: no deadlines
  EXPECT_EQ(t.jitter_count, 0U);     // lockstep: no jitter
  EXPECT_EQ(s.stats(TaskId::planning).count, 0U);
}

TEST(Scheduler, RealtimeJitterAndDeadlineMisses) {
  FakeClock clk;
  Scheduler s;
  s.init(clk);
  const std::uint64_t T = 10'000'000;  // 10 ms in ns
  // Release n nominally at n·T; the task starts 30, 10, 50 µs late and runs 1, 1, 12 ms.
  const std::uint64_t late_us[] = {30, 10, 50};
  const std::uint64_t run_us[] = {1000, 1000, 12000};
  for (std::uint64_t n = 0; n < 3; ++n) {
    clk.now = n * T + late_us[n] * 1000;
    s.on_release(n, n * T);
    auto sp = s.begin(TaskId::control);
    clk.spend(run_us[n] * 1000);
    (void)s.end(sp);
  }
  const TaskStats& t = s.stats(TaskId::control);
  EXPECT_EQ(t.jitter_count, 3U);
  EXPECT_EQ(t.jitter_last_ns, 50'000U);
  EXPECT_EQ(t.jitter_max_ns, 50'000U);
  EXPECT_EQ(t.jitter_mean_ns(), 30'000U);  // (30+10+50)/3 µs
  // The third ends at 2T + 50 µs + 12 ms > deadline 3T: one miss; 12 ms > 2 ms budget: overrun.
  EXPECT_EQ(t.deadline_misses, 1U);
  EXPECT_EQ(t.overruns, 1U);
  EXPECT_EQ(t.long_exec_misses, 1U);  // its own 12 ms, not a late start
  EXPECT_EQ(t.late_start_misses, 0U);
  // Planning released only at tick 0 → one jitter sample.
  EXPECT_EQ(s.stats(TaskId::planning).jitter_count, 1U);
  EXPECT_EQ(s.stats(TaskId::planning).jitter_last_ns, 30'000U);
}

TEST(Scheduler, HoldTicksArmNoDeadlinesButCountOverruns) {
  FakeClock clk;
  Scheduler s;
  s.init(clk);
  s.on_release(0, 0, /*deadlines=*/false);  // planning phase: the vehicle is held
  auto sp = s.begin(TaskId::dp_slice);
  clk.spend(15'000'000);  // 15 ms: past the next release, 25× the 600 µs slice budget
  (void)s.end(sp);
  EXPECT_EQ(s.stats(TaskId::dp_slice).deadline_misses, 0U);
  EXPECT_EQ(s.stats(TaskId::dp_slice).overruns, 1U);
  EXPECT_EQ(s.stats(TaskId::dp_slice).jitter_count, 1U);
  s.on_release(2, 20'000'000);  // released: now 15 ms, 5 ms early is no jitter (clamped to 0)
  sp = s.begin(TaskId::control);
  clk.spend(16'000'000);        // ends at 31 ms > deadline 30 ms
  (void)s.end(sp);
  EXPECT_EQ(s.stats(TaskId::control).deadline_misses, 1U);
  EXPECT_EQ(s.stats(TaskId::control).jitter_last_ns, 0U);
}

TEST(Scheduler, DeadlineMissesAreSplitByCause) {
  FakeClock clk;
  Scheduler s;
  s.init(clk);
  const std::uint64_t T = 10'000'000;
  // Release 0 starts 9.5 ms late (a stalled CPU) and runs 1 ms, within its 2 ms budget.
  clk.now = 9'500'000;
  s.on_release(0, 0);
  auto sp = s.begin(TaskId::control);
  clk.spend(1'000'000);
  (void)s.end(sp);
  // Release 1 starts on time and runs 11 ms (over its budget).
  clk.now = T;
  s.on_release(1, T);
  sp = s.begin(TaskId::control);
  clk.spend(11'000'000);
  (void)s.end(sp);
  // Release 2: its input (the host's tick) is overdue.
  s.input_deadline_miss(TaskId::control);
  // Release 3: on time, within budget, no miss.
  clk.now = 3 * T + 10'000;
  s.on_release(3, 3 * T);
  sp = s.begin(TaskId::control);
  clk.spend(500'000);
  (void)s.end(sp);
  const TaskStats& t = s.stats(TaskId::control);
  EXPECT_EQ(t.deadline_misses, 3U);
  EXPECT_EQ(t.late_start_misses, 1U);
  EXPECT_EQ(t.long_exec_misses, 1U);
  EXPECT_EQ(t.input_late_misses, 1U);
  EXPECT_EQ(t.overruns, 1U);
}

TEST(Scheduler, SlicePolicyLockstepFixedRealtimeByRemainingTime) {
  FakeClock clk;
  Scheduler lock;
  clk.running = false;
  lock.init(clk);
  lock.on_release(0, 0);
  EXPECT_TRUE(lock.may_run_slice(4));
  EXPECT_FALSE(lock.may_run_slice(5));  // max_slices = 5 whatever the time
  clk.spend(9'900'000);
  EXPECT_TRUE(lock.may_run_slice(0));   // lockstep ignores time: deterministic slice count

  FakeClock rc;
  Scheduler rt;
  rt.init(rc);
  rt.on_release(0, 0);
  EXPECT_EQ(rt.next_release_ns(), 10'000'000U);
  // Reserve = slice budget 600 µs + release guard 1000 µs = 1.6 ms.
  EXPECT_EQ(rt.realtime_slice_reserve_ns(), 1'600'000U);
  rc.now = 8'400'000;  // 8.4 ms + 1.6 ms = 10 ms: still fits
  EXPECT_TRUE(rt.may_run_slice(0));
  EXPECT_TRUE(rt.may_run_slice(5));    // no lockstep cap of 5: the DP takes the idle time
  EXPECT_TRUE(rt.may_run_slice(199));
  EXPECT_FALSE(rt.may_run_slice(200)); // kRealtimeMaxSlicesPerPeriod
  rc.now = 8'400'001;
  EXPECT_FALSE(rt.may_run_slice(0));
}

TEST(Scheduler, RealtimeDpFillsThePeriodIdleTime) {
  // 100 µs slices from the release at 0 until one no longer fits: slices start at
  // 0, 0.1, ..., k·0.1 ms while k·0.1 + 1.6 ≤ 10 → k ≤ 84 → 85 slices, 8.5 ms of DP per
  // period (lockstep runs 5 slices, 0.5 ms).
  FakeClock clk;
  Scheduler s;
  s.init(clk);
  s.on_release(0, 0);
  int n = 0;
  for (; s.may_run_slice(n); ++n) {
    auto sp = s.begin(TaskId::dp_slice);
    clk.spend(100'000);
    (void)s.end(sp);
  }
  EXPECT_EQ(n, 85);
  EXPECT_EQ(clk.now, 8'500'000U);
  EXPECT_EQ(s.stats(TaskId::dp_slice).deadline_misses, 0U);
  EXPECT_EQ(s.stats(TaskId::dp_slice).overruns, 0U);
}

TEST(Scheduler, RealtimeReserveFollowsTheRecentWorstSlice) {
  FakeClock clk;
  Scheduler s;
  s.init(clk);
  s.on_release(0, 0, /*deadlines=*/false);
  auto sp = s.begin(TaskId::dp_slice);
  clk.spend(3'200'000);  // one 3.2 ms slice (e.g. a role decision)
  (void)s.end(sp);
  EXPECT_EQ(s.realtime_slice_reserve_ns(), 4'200'000U);  // 3.2 + 1.0 ms guard
  sp = s.begin(TaskId::dp_slice);
  clk.spend(100'000);
  (void)s.end(sp);
  // Decay: 3 200 000 − 3 200 000/16 = 3 000 000 > 100 000.
  EXPECT_EQ(s.realtime_slice_reserve_ns(), 4'000'000U);
  sp = s.begin(TaskId::dp_slice);
  clk.spend(20'000'000);  // 20 ms: capped at half a period
  (void)s.end(sp);
  EXPECT_EQ(s.realtime_slice_reserve_ns(), 6'000'000U);  // 5 ms cap + 1 ms guard
}

TEST(Scheduler, LoadWindowRollsEveryPlanningPeriod) {
  FakeClock clk;
  Scheduler s;
  clk.running = false;
  s.init(clk);
  for (std::uint64_t n = 0; n < 10; ++n) {  // ticks 0..9: 1 ms of control each
    s.on_release(n, 0);
    auto sp = s.begin(TaskId::control);
    clk.spend(1'000'000);
    (void)s.end(sp);
  }
  EXPECT_EQ(s.busy_ns_last_window(), 0U);  // window not closed yet
  s.on_release(10, 0);
  EXPECT_EQ(s.busy_ns_last_window(), 10'000'000U);
  EXPECT_DOUBLE_EQ(s.load_percent(), 10.0);  // 10 ms busy in 100 ms
}

}  // namespace
}  // namespace gw::fw

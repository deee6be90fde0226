// Execution-time profile of the scheduler: the log-scale histogram and its percentiles, the
// preemption label (time the thread lost, from the clock's CPU-time checkpoint to the span's
// end), overruns split into preempted and the code's own — on a fake clock — a task that really
// busy-waits past its budget on the host clock (a lower bound: it cannot pass by chance), and
// the host's CPU-time window (hal::CpuWindow) around real spans.
#include <gtest/gtest.h>

#include <time.h>

#include <cstdint>
#include <optional>

#include "firmware/scheduler/exec_histogram.hpp"
#include "firmware/scheduler/scheduler.hpp"
#include "hal/posix/posix_clock.hpp"

namespace gw::fw {
namespace {

// Raw time moves by `tick_ns` at every read (a busy-wait loop makes progress); the time the
// thread's CPU clock misses (switched out, stolen) is set by the test.
class FakeClock final : public hal::Clock {
 public:
  bool free_running() const override { return running; }
  bool running = true;  // real time (free-running) or lockstep (stepped)
  std::uint64_t now_ns() const override { return raw; }
  bool sleep_until_ns(std::uint64_t) override { return true; }
  std::uint64_t monotonic_raw_ns() const override {
    raw += tick_ns;
    return raw;
  }
  // CPU time follows the raw clock less what the test says was stolen.
  std::uint64_t thread_cpu_time_ns() const override { return raw - stolen; }
  // A platform's earlier checkpoint (hal::CpuWindow); unset: both clocks now.
  hal::CpuMark cpu_mark() const override { return mark ? *mark : hal::Clock::cpu_mark(); }
  mutable std::uint64_t raw = 1'000'000;
  std::uint64_t stolen = 0;
  std::uint64_t tick_ns = 0;
  std::optional<hal::CpuMark> mark;
};

// The host's measurement clocks on a stepped time base (as the lockstep clock has them).
class HostClock final : public hal::Clock {
 public:
  std::uint64_t now_ns() const override { return 0; }
  bool sleep_until_ns(std::uint64_t) override { return true; }
  bool free_running() const override { return false; }
  std::uint64_t monotonic_raw_ns() const override { return hal::monotonic_raw_now_ns(); }
  std::uint64_t thread_cpu_time_ns() const override { return hal::thread_cpu_now_ns(); }
};

TEST(ExecHistogram, BucketsCoverEveryValueContiguously) {
  for (std::size_t b = 0; b + 1 < ExecHistogram::kBuckets; ++b) {
    ASSERT_EQ(ExecHistogram::upper_edge(b) + 1, ExecHistogram::lower_edge(b + 1)) << b;
    ASSERT_EQ(ExecHistogram::bucket_of(ExecHistogram::lower_edge(b)), b);
    ASSERT_EQ(ExecHistogram::bucket_of(ExecHistogram::upper_edge(b)), b);
  }
  // Relative width ≤ 1/16 above the exact range.
  for (std::size_t b = ExecHistogram::kSub; b + 1 < ExecHistogram::kBuckets; ++b) {
    const double lo = static_cast<double>(ExecHistogram::lower_edge(b));
    const double w = static_cast<double>(ExecHistogram::upper_edge(b)) - lo + 1.0;
    ASSERT_LE(w / lo, 1.0 / 16.0 + 1e-12) << b;
  }
  EXPECT_EQ(ExecHistogram::bucket_of(std::uint64_t{1} << 40), ExecHistogram::kBuckets - 1);
}

TEST(ExecHistogram, PercentilesByNearestRankWithinOneBucket) {
  ExecHistogram h;
  EXPECT_EQ(h.percentile(0.5), 0U);
  // 1000 samples: 1..1000 µs.
  for (std::uint64_t k = 1; k <= 1000; ++k) h.add(k * 1000);
  EXPECT_EQ(h.count(), 1000U);
  EXPECT_EQ(h.min(), 1000U);
  EXPECT_EQ(h.max(), 1'000'000U);
  const struct {
    double q;
    std::uint64_t exact;
  } cases[] = {{0.5, 500'000}, {0.9, 900'000}, {0.99, 990'000}, {0.999, 999'000}};
  for (const auto& c : cases) {
    const std::uint64_t p = h.percentile(c.q);
    EXPECT_GE(p, c.exact) << c.q;  // never below the true quantile
    EXPECT_LE(static_cast<double>(p), static_cast<double>(c.exact) * (1.0 + 1.0 / 16.0)) << c.q;
  }
  EXPECT_EQ(h.percentile(1.0), 1'000'000U);
  // One outlier moves the max and p99.9 of 1000, not p99.
  h.add(300'000'000);
  EXPECT_EQ(h.max(), 300'000'000U);
  EXPECT_LE(h.percentile(0.99), 1'000'000U + 1'000'000U / 16);
  h.clear();
  EXPECT_EQ(h.count(), 0U);
}

TEST(ExecProfile, BusyWaitPastTheBudgetIsAnOverrunOfTheCode) {
  FakeClock clk;
  clk.tick_ns = 1000;  // every clock read costs 1 µs of "time"
  Scheduler s;
  clk.running = false;
  s.init(clk);
  const std::uint64_t budget_ns = task_spec(TaskId::control).budget_us * 1000ULL;
  for (int rel = 0; rel < 10; ++rel) {
    s.on_release(static_cast<std::uint64_t>(rel), 0);
    const auto sp = s.begin(TaskId::control);
    // Release 7 busy-waits 1.5 budgets; the others 100 µs.
    const std::uint64_t spin = rel == 7 ? budget_ns * 3 / 2 : 100'000;
    const std::uint64_t t0 = clk.monotonic_raw_ns();
    while (clk.monotonic_raw_ns() - t0 < spin) {
    }
    (void)s.end(sp);
  }
  const TaskStats& st = s.stats(TaskId::control);
  EXPECT_EQ(st.count, 10U);
  EXPECT_EQ(st.overruns, 1U);
  EXPECT_EQ(st.overruns_preempted, 0U);
  EXPECT_EQ(st.overruns_clean(), 1U);
  EXPECT_EQ(st.preempted, 0U);
  EXPECT_GE(st.hist_clean.max(), budget_ns * 3 / 2);
  EXPECT_EQ(st.hist_clean.count(), 10U);
  EXPECT_LT(st.hist.percentile(0.5), 200'000U);
}

TEST(ExecProfile, PreemptedReleasesAreLabelledAndKeptOutOfTheCleanHistogram) {
  FakeClock clk;
  Scheduler s;
  clk.running = false;
  s.init(clk);
  for (int rel = 0; rel < 100; ++rel) {
    s.on_release(static_cast<std::uint64_t>(rel), 0);
    const auto sp = s.begin(TaskId::control);
    if (rel % 25 == 3) {
      clk.raw += 5'000'000;  // the OS ran someone else for 5 ms: the thread's CPU clock stood
      clk.stolen += 5'000'000 - 2'000;  // still for all but the 2 µs of its own work
    } else {
      clk.raw += 2'000;
    }
    (void)s.end(sp);
  }
  const TaskStats& st = s.stats(TaskId::control);
  EXPECT_EQ(st.preempted, 4U);
  EXPECT_EQ(st.overruns, 4U);
  EXPECT_EQ(st.overruns_preempted, 4U);
  EXPECT_EQ(st.overruns_clean(), 0U);
  EXPECT_EQ(st.hist.max(), 5'000'000U);
  EXPECT_EQ(st.hist_clean.count(), 96U);
  EXPECT_EQ(st.hist_clean.max(), 2'000U);
  // The CPU clock is read outside the span: time lost between two releases labels neither.
  clk.raw += 1'000'000;
  clk.stolen += 1'000'000;
  s.on_release(100, 0);
  const auto sp = s.begin(TaskId::control);
  clk.raw += 2'000;
  (void)s.end(sp);
  EXPECT_EQ(s.stats(TaskId::control).preempted, 4U);
}

TEST(ExecProfile, TimeStolenFromTheThreadIsLabelledPreemptedAboveTheThreshold) {
  FakeClock clk;
  Scheduler s;
  clk.running = false;
  s.init(clk);
  auto run = [&](std::uint64_t exec_ns, std::uint64_t stolen_ns) {
    const auto sp = s.begin(TaskId::control);
    clk.raw += exec_ns;
    clk.stolen += stolen_ns;  // host time passed that the thread's CPU clock did not see
    (void)s.end(sp);
  };
  run(3'000, 0);
  run(40'000, 38'000);  // an interrupt or another guest took 38 µs: preempted
  run(9'000, kStolenTimeThresholdNs);  // at the threshold: the code's own
  const TaskStats& st = s.stats(TaskId::control);
  EXPECT_EQ(st.preempted, 1U);
  EXPECT_EQ(st.hist_clean.count(), 2U);
  EXPECT_EQ(st.hist_clean.max(), 9'000U);
  EXPECT_EQ(st.hist.max(), 40'000U);
}

// Lost time counts from the checkpoint the clock gives: a span that lost time is labelled
// whatever the checkpoint; from an earlier checkpoint a long span is also labelled for time
// lost before it began, a short one never.
TEST(ExecProfile, LostTimeCountsFromTheClocksCheckpoint) {
  FakeClock clk;
  Scheduler s;
  clk.running = false;
  s.init(clk);
  clk.mark = hal::CpuMark{clk.raw, clk.raw - clk.stolen};
  clk.raw += 1'000'000;  // lost between the checkpoint and the spans: 1 ms
  clk.stolen += 1'000'000;
  auto run = [&](std::uint64_t exec_ns, std::uint64_t stolen_ns) {
    const auto sp = s.begin(TaskId::control);
    clk.raw += exec_ns;
    clk.stolen += stolen_ns;
    (void)s.end(sp);
  };
  run(3'000, 0);  // short: it cannot have lost more than its length
  EXPECT_EQ(s.stats(TaskId::control).preempted, 0U);
  run(9'000, 0);  // long: labelled for the loss before it
  EXPECT_EQ(s.stats(TaskId::control).preempted, 1U);
  clk.mark = hal::CpuMark{clk.raw, clk.raw - clk.stolen};  // the checkpoint moves past the loss
  run(9'000, 0);
  EXPECT_EQ(s.stats(TaskId::control).preempted, 1U);
  run(40'000, 38'000);  // lost inside the span: labelled from any checkpoint
  EXPECT_EQ(s.stats(TaskId::control).preempted, 2U);
}

// The same on the host's clocks. A sleep loses time (the CPU clock stands still), so the
// window's checkpoint before a sleep labels the first long span after it; that span's
// CPU-time read moves the checkpoint, so the next long span is the code's own again. A real
// preemption can label a busy-wait too, rarely: the unlabelled cases take the best of tries.
TEST(ExecProfile, CpuWindowLabelsTheFirstLongSpanAfterALossAndThenMoves) {
  const hal::PosixClock host;
  auto busy = [&](std::uint64_t ns) {
    const std::uint64_t until = host.monotonic_raw_ns() + ns;
    while (host.monotonic_raw_ns() < until) {
    }
  };
  auto sleep_ms = [] {
    const timespec ts{0, 2'000'000};
    nanosleep(&ts, nullptr);
  };
  // One try: sleep, then a short span, then two long ones; the label and exec time of each.
  struct Try {
    std::uint32_t label[3] = {};
    std::uint64_t exec[3] = {};
  };
  auto once = [&](bool window) {
    Try r;
    Scheduler s;
    s.init(host);
    std::optional<hal::CpuWindow> w;
    if (window) w.emplace();
    sleep_ms();
    std::uint32_t before = 0;
    for (int i = 0; i < 3; ++i) {
      const auto sp = s.begin(TaskId::control);
      busy(i == 0 ? 1'000 : 60'000);
      r.exec[i] = s.end(sp);
      r.label[i] = s.stats(TaskId::control).preempted - before;
      before = s.stats(TaskId::control).preempted;
    }
    return r;
  };
  bool clean_after = false, clean_without = false;
  for (int t = 0; t < 5 && !(clean_after && clean_without); ++t) {
    const Try in = once(true), out = once(false);
    // A span that took no longer than the threshold is never labelled (a preemption that
    // makes the 1 µs busy-wait longer makes it a long span).
    for (const Try* r : {&in, &out})
      if (r->exec[0] <= kStolenTimeThresholdNs) {
        EXPECT_EQ(r->label[0], 0U) << r->exec[0];
      }
    // The sleep is before it, counted from the window's checkpoint (unless the first span
    // was long and its CPU-time read moved the checkpoint already).
    if (in.exec[0] <= kStolenTimeThresholdNs) {
      EXPECT_EQ(in.label[1], 1U) << "the sleep before it";
    }
    clean_after = clean_after || in.label[2] == 0;
    clean_without = clean_without || (out.label[1] == 0 && out.label[2] == 0);
  }
  EXPECT_TRUE(clean_after) << "the checkpoint did not move past the sleep";
  EXPECT_TRUE(clean_without) << "without a window the sleep before a span labelled it";
}

TEST(ExecProfile, RealBusyWaitOnTheHostClockIsReportedAsOverrun) {
  HostClock clk;
  Scheduler s;
  s.init(clk);
  const std::uint64_t budget_ns = task_spec(TaskId::dp_slice).budget_us * 1000ULL;
  s.on_release(0, 0);
  const auto sp = s.begin(TaskId::dp_slice);
  const std::uint64_t t0 = clk.monotonic_raw_ns();
  while (clk.monotonic_raw_ns() - t0 < budget_ns + 200'000) {
  }
  (void)s.end(sp);
  const TaskStats& st = s.stats(TaskId::dp_slice);
  EXPECT_EQ(st.overruns, 1U);  // ran at least budget + 200 µs: an overrun whatever the load
  EXPECT_GE(st.hist.max(), budget_ns + 200'000);
  // Whether it is the code's own or preempted depends on the machine; the two add up.
  EXPECT_EQ(st.overruns_clean() + st.overruns_preempted, 1U);
  EXPECT_EQ(st.hist_clean.count() + st.preempted, 1U);
}

TEST(ExecProfile, CpuSpanFromFirstBeginToLastEnd) {
  FakeClock clk;
  Scheduler s;
  clk.running = false;
  s.init(clk);
  EXPECT_EQ(s.measured_span_ns(), 0U);
  auto a = s.begin(TaskId::control);
  clk.raw += 1'000;
  (void)s.end(a);
  clk.raw += 9'000;
  auto b = s.begin(TaskId::planning);
  clk.raw += 3'000;
  (void)s.end(b);
  EXPECT_EQ(s.measured_span_ns(), 13'000U);
  EXPECT_EQ(s.stats(TaskId::control).total_ns + s.stats(TaskId::planning).total_ns, 4'000U);
}

}  // namespace
}  // namespace gw::fw

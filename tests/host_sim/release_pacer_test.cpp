// ReleasePacer: absolute releases epoch + n·T, and the jitter / overrun figures it records.
#include <gtest/gtest.h>

#include "sim_host/host_sim/release_pacer.hpp"
#include "tests/host_sim/fake_host_clock.hpp"

namespace gw::sim {
namespace {

using testing::FakeHostClock;

TEST(ReleasePacer, SleepsToAbsoluteReleasesWithoutDrift) {
  FakeHostClock c;
  c.wake_latency_ns = 50'000;  // every wake-up 50 µs late
  ReleasePacer p(c, 0.01);
  const std::uint64_t epoch = c.now_ns();
  p.start(epoch);
  for (long n = 0; n < 5; ++n) {
    p.wait(n);
    // Late wake-ups do not add up: release n is at epoch + n·10 ms, woken 50 µs after it.
    EXPECT_EQ(c.now_ns(), epoch + static_cast<std::uint64_t>(n) * 10'000'000U + 50'000U);
  }
  const ReleaseStats& s = p.stats();
  EXPECT_EQ(s.ticks, 5);
  EXPECT_DOUBLE_EQ(s.max_late_us, 50.0);
  EXPECT_DOUBLE_EQ(s.mean_late_us, 50.0);
  EXPECT_EQ(s.late_over_1ms, 0);
  // Release 0 is at the epoch, which has passed by the time of the wait (50 µs later it woke,
  // and "now" was not past it before the sleep): no overrun.
  EXPECT_EQ(s.overruns, 0);
}

TEST(ReleasePacer, WorkPastTheNextReleaseIsAnOverrunRunAtOnce) {
  FakeHostClock c;
  ReleasePacer p(c, 0.01);
  const std::uint64_t epoch = c.now_ns();
  p.start(epoch);
  p.wait(0);
  c.advance_ns(12'000'000);  // tick 0's work took 12 ms: release 1 (at 10 ms) has passed
  p.wait(1);
  EXPECT_EQ(c.now_ns(), epoch + 12'000'000U);  // no sleep, and release 2 stays at 20 ms
  p.wait(2);
  EXPECT_EQ(c.now_ns(), epoch + 20'000'000U);
  const ReleaseStats& s = p.stats();
  EXPECT_EQ(s.ticks, 3);
  EXPECT_EQ(s.overruns, 1);
  EXPECT_DOUBLE_EQ(s.max_late_us, 2000.0);
  EXPECT_DOUBLE_EQ(s.mean_late_us, 2000.0 / 3.0);
  EXPECT_EQ(s.late_over_1ms, 1);
}

}  // namespace
}  // namespace gw::sim

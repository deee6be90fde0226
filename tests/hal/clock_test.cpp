#include <gtest/gtest.h>

#include <thread>

#include "hal/posix/posix_clock.hpp"

namespace gw::hal {
namespace {

TEST(HalClock, LockstepMovesOnlyForwardAndOnlyWhenAdvanced) {
  LockstepClock c(1000);
  EXPECT_EQ(c.now_ns(), 1000U);
  c.advance_to(10'000'000);
  c.advance_to(5);  // ignored: time never goes back
  EXPECT_EQ(c.now_ns(), 10'000'000U);
  EXPECT_TRUE(c.sleep_until_ns(10'000'000));  // already there: returns at once
}

TEST(HalClock, LockstepPumpReleasesTheSleeper) {
  LockstepClock c;
  int sync_frames = 0;
  // Each pump call stands for reading one sync frame that advances time by 10 ms.
  c.set_pump([&] {
    ++sync_frames;
    c.advance_to(static_cast<std::uint64_t>(sync_frames) * 10'000'000ULL);
    return true;
  });
  EXPECT_TRUE(c.sleep_until_ns(30'000'000));
  EXPECT_EQ(sync_frames, 3);  // 10, 20, 30 ms
  c.set_pump([] { return false; });
  EXPECT_FALSE(c.sleep_until_ns(40'000'000));  // master gone
}

TEST(HalClock, LockstepSleeperWokenByAnotherThreadOrShutdown) {
  LockstepClock c;
  std::thread t([&] { c.advance_to(20'000'000); });
  EXPECT_TRUE(c.sleep_until_ns(20'000'000));
  t.join();
  std::thread s([&] { c.shutdown(); });
  EXPECT_FALSE(c.sleep_until_ns(99'000'000));
  s.join();
}

TEST(HalClock, PosixAbsoluteSleepReachesItsDeadline) {
  PosixClock c;
  const std::uint64_t deadline = c.now_ns() + 2'000'000;
  EXPECT_TRUE(c.sleep_until_ns(deadline));
  EXPECT_GE(c.now_ns(), deadline);  // an absolute sleep never returns early
  const std::uint64_t cpu0 = c.thread_cpu_time_ns();
  volatile double x = 0;
  for (int i = 0; i < 200000; ++i) x = x + 1.0;
  EXPECT_GT(c.thread_cpu_time_ns(), cpu0);
  EXPECT_GT(c.monotonic_raw_ns(), 0U);
}

}  // namespace
}  // namespace gw::hal

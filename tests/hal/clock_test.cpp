#include <gtest/gtest.h>

#include <string>

#include "can_dbc/greenwave_dbc.hpp"
#include "hal/lockstep/lockstep_clock.hpp"
#include "hal/posix/posix_clock.hpp"
#include "hal/ringbus/inproc_bus.hpp"

namespace gw::hal {
namespace {

constexpr std::uint64_t kP = 10'000'000;  // base period [ns]

CanFrame sync_frame(std::uint32_t tick, dbc::SimSyncCommand cmd) {
  dbc::SimSync m;
  m.tick = tick;
  m.period_ms = 10;
  m.command = cmd;
  CanFrame f;
  f.id = dbc::SimSync::kId;
  f.len = dbc::SimSync::kDlc;
  EXPECT_EQ(dbc::pack(m, f.data), dbc::Status::ok);
  return f;
}

CanFrame data_frame(std::uint32_t id, std::uint8_t b) {
  CanFrame f;
  f.id = id;
  f.len = 1;
  f.data[0] = b;
  return f;
}

struct Bus {
  std::unique_ptr<CanPort> host, node;
  explicit Bus(const std::string& name) {
    std::string err;
    host = open_inproc_port(name, err);
    node = open_inproc_port(name, err);
  }
};

TEST(HalLockstepClock, SimSyncIsTheReleaseAndStepsTimeWhenDelivered) {
  Bus bus("clock_test_lockstep");
  PosixClock host;
  LockstepClock c(*bus.node, host, kP);
  EXPECT_FALSE(c.free_running());
  Release r;
  EXPECT_EQ(c.wait_release(r, 0), Wake::none);  // nothing on the bus
  // Two frames, the Hold SimSync, then a frame of the next tick.
  ASSERT_EQ(bus.host->send(data_frame(0x100, 1)), Status::ok);
  ASSERT_EQ(bus.host->send(data_frame(0x101, 2)), Status::ok);
  ASSERT_EQ(bus.host->send(sync_frame(0, dbc::SimSyncCommand::hold)), Status::ok);
  ASSERT_EQ(bus.host->send(data_frame(0x102, 3)), Status::ok);
  ASSERT_EQ(c.wait_release(r, 0), Wake::release);
  EXPECT_EQ(r.index, 0U);  // first Hold release
  EXPECT_EQ(r.time_ns, kP);
  CanFrame f;
  ASSERT_EQ(c.port().receive(f, 0), Status::ok);
  EXPECT_EQ(f.id, 0x100U);
  EXPECT_EQ(c.now_ns(), 0U);  // the tick's frames come at the previous tick's time
  ASSERT_EQ(c.port().receive(f, 0), Status::ok);
  EXPECT_EQ(f.id, 0x101U);
  ASSERT_EQ(c.port().receive(f, 0), Status::ok);
  EXPECT_EQ(f.id, dbc::SimSync::kId);
  EXPECT_EQ(c.now_ns(), kP);  // delivering the SimSync steps time
  EXPECT_EQ(c.port().receive(f, 0), Status::timeout);  // the next tick's frame waits
  // Next release: Run tick 7 numbers the release by the host's tick.
  ASSERT_EQ(bus.host->send(sync_frame(7, dbc::SimSyncCommand::run)), Status::ok);
  ASSERT_EQ(c.wait_release(r, 0), Wake::release);
  EXPECT_EQ(r.index, 7U);
  ASSERT_EQ(c.port().receive(f, 0), Status::ok);
  EXPECT_EQ(f.id, 0x102U);
  ASSERT_EQ(c.port().receive(f, 0), Status::ok);
  EXPECT_EQ(c.now_ns(), 2 * kP);
  EXPECT_EQ(c.releases(), 2U);
  // A second Hold is Hold release 1; sends go straight to the bus.
  ASSERT_EQ(bus.host->send(sync_frame(0, dbc::SimSyncCommand::hold)), Status::ok);
  ASSERT_EQ(c.wait_release(r, 0), Wake::release);
  EXPECT_EQ(r.index, 1U);
  ASSERT_EQ(c.port().send(data_frame(0x200, 9)), Status::ok);
  ASSERT_EQ(bus.host->receive(f, 0), Status::ok);
  EXPECT_EQ(f.id, 0x200U);
}

TEST(HalLockstepClock, FramesWithoutSimSyncAreHandedOverAndAMalformedSyncIsNoRelease) {
  Bus bus("clock_test_frames");
  PosixClock host;
  LockstepClock c(*bus.node, host, kP);
  CanFrame bad = sync_frame(1, dbc::SimSyncCommand::run);
  bad.len = 3;  // wrong DLC: the decoder drops it, so it releases nothing
  ASSERT_EQ(bus.host->send(data_frame(0x100, 1)), Status::ok);
  ASSERT_EQ(bus.host->send(bad), Status::ok);
  Release r;
  ASSERT_EQ(c.wait_release(r, 0), Wake::frames);
  CanFrame f;
  ASSERT_EQ(c.port().receive(f, 0), Status::ok);
  ASSERT_EQ(c.port().receive(f, 0), Status::ok);
  EXPECT_EQ(f.len, 3U);
  EXPECT_EQ(c.port().receive(f, 0), Status::timeout);
  EXPECT_EQ(c.now_ns(), 0U);
  // More frames than the queue holds before the SimSync: handed over in parts, in order.
  for (std::size_t i = 0; i < LockstepClock::kQueueCapacity + 5; ++i)
    ASSERT_EQ(bus.host->send(data_frame(0x100, static_cast<std::uint8_t>(i))), Status::ok);
  ASSERT_EQ(bus.host->send(sync_frame(0, dbc::SimSyncCommand::run)), Status::ok);
  ASSERT_EQ(c.wait_release(r, 0), Wake::frames);
  std::size_t n = 0;
  while (c.port().receive(f, 0) == Status::ok) EXPECT_EQ(f.data[0], static_cast<std::uint8_t>(n++));
  EXPECT_EQ(n, LockstepClock::kQueueCapacity);
  ASSERT_EQ(c.wait_release(r, 0), Wake::release);
  while (c.port().receive(f, 0) == Status::ok) ++n;
  EXPECT_EQ(n, LockstepClock::kQueueCapacity + 6);
  EXPECT_EQ(c.now_ns(), kP);
  EXPECT_FALSE(c.idle_until_ns(0, 0));  // no idle time between lockstep releases
}

TEST(HalPosixClock, AbsoluteSleepReachesItsDeadline) {
  PosixClock c;
  EXPECT_TRUE(c.free_running());
  const std::uint64_t deadline = c.now_ns() + 2'000'000;
  EXPECT_TRUE(c.sleep_until_ns(deadline));
  EXPECT_GE(c.now_ns(), deadline);  // an absolute sleep never returns early
  const std::uint64_t cpu0 = c.thread_cpu_time_ns();
  volatile double x = 0;
  for (int i = 0; i < 200000; ++i) x = x + 1.0;
  EXPECT_GT(c.thread_cpu_time_ns(), cpu0);
  EXPECT_GT(c.monotonic_raw_ns(), 0U);
  Release r;
  EXPECT_EQ(c.wait_release(r, 0), Wake::none);  // no period: no releases
}

TEST(HalPosixClock, ReleasesEveryPeriodNumberedAndDroppedWhenAWholePeriodIsLost) {
  constexpr std::uint64_t kShort = 20'000'000;
  PosixClock c(kShort);
  Release r;
  ASSERT_EQ(c.wait_release(r, 1'000'000), Wake::release);
  EXPECT_EQ(r.index, 0U);
  EXPECT_GE(c.now_ns(), r.time_ns);
  const std::uint64_t first = r.time_ns;
  ASSERT_EQ(c.wait_release(r, 1'000'000), Wake::release);
  EXPECT_EQ(r.index, 1U);
  EXPECT_EQ(r.time_ns, first + kShort);  // absolute: k·T, no drift
  // A "tick" that takes over two periods: the releases it overran are dropped, not run.
  ASSERT_TRUE(c.sleep_until_ns(r.time_ns + 3 * kShort + kShort / 2));
  ASSERT_EQ(c.wait_release(r, 1'000'000), Wake::release);
  EXPECT_EQ(r.index, 2U);
  EXPECT_GE(c.skipped_releases(), 2U);
  EXPECT_EQ((r.time_ns - first) % kShort, 0U);
  // Idle time before the next release exists only well before it.
  EXPECT_FALSE(c.idle_until_ns(r.time_ns + kShort, 0));
  EXPECT_EQ(c.wait_release(r, 0), Wake::none);  // not due yet, no wait
}

}  // namespace
}  // namespace gw::hal

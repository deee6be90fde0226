// greenwave-attack's bus-time pace and its release check (sim_host/attack/run_clock.hpp).
#include "sim_host/attack/run_clock.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

gw::dbc::SimSync sync(gw::dbc::SimSyncCommand c, std::uint32_t tick) {
  gw::dbc::SimSync s;
  s.command = c;
  s.tick = tick;
  s.period_ms = 10;
  return s;
}

constexpr auto kHold = gw::dbc::SimSyncCommand::hold;
constexpr auto kRun = gw::dbc::SimSyncCommand::run;
constexpr auto kStop = gw::dbc::SimSyncCommand::stop;

}  // namespace

TEST(AttackRunClock, HearsTheReleaseOnlyAfterHoldTicksAndRunTickZero) {
  gw::sim::RunClock c(1);
  EXPECT_FALSE(c.running());
  for (std::uint32_t k = 0; k < 3; ++k) c.on_sync(sync(kHold, k));
  EXPECT_FALSE(c.running());
  EXPECT_EQ(c.hold_syncs(), 3U);
  c.on_sync(sync(kRun, 0));
  EXPECT_TRUE(c.running());
  EXPECT_TRUE(c.heard_release());
  c.on_sync(sync(kRun, 1));
  c.on_sync(sync(kStop, 1));
  EXPECT_EQ(c.tick(), 1U);
  EXPECT_EQ(c.hold_syncs(), 3U);
}

TEST(AttackRunClock, AJoinAfterTheReleaseIsNamedWithItsFirstRunTick) {
  gw::sim::RunClock late(1);
  late.on_sync(sync(kRun, 57));
  EXPECT_TRUE(late.running());
  EXPECT_FALSE(late.heard_release());
  EXPECT_EQ(late.first_run_tick(), 57U);
  // Run tick 0 without the planning phase before it: joined in the very tick of the release.
  gw::sim::RunClock no_hold(1);
  no_hold.on_sync(sync(kRun, 0));
  EXPECT_FALSE(no_hold.heard_release());
}

TEST(AttackRunClock, DueOnceEveryNRunTicksAndNeverBeforeTheRelease) {
  gw::sim::RunClock c(3);
  c.on_sync(sync(kHold, 0));
  EXPECT_FALSE(c.take_due());
  std::vector<std::uint32_t> due;
  for (std::uint32_t k = 0; k < 10; ++k) {
    c.on_sync(sync(kRun, k));
    if (c.take_due()) due.push_back(k);
    EXPECT_FALSE(c.take_due());  // once per due tick, however often asked
  }
  EXPECT_EQ(due, (std::vector<std::uint32_t>{0, 3, 6, 9}));
}

TEST(AttackRunClock, TicksMissedWhileNotReadingAreDueOnce) {
  gw::sim::RunClock c(1);
  c.on_sync(sync(kHold, 0));
  c.on_sync(sync(kRun, 0));
  EXPECT_TRUE(c.take_due());
  for (std::uint32_t k = 1; k <= 20; ++k) c.on_sync(sync(kRun, k));  // one read, 20 ticks
  EXPECT_TRUE(c.take_due());
  EXPECT_FALSE(c.take_due());
  c.on_sync(sync(kRun, 21));
  EXPECT_TRUE(c.take_due());
}

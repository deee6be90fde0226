// CommandWatchdog: the fallback deceleration after kCommandTimeoutS without a SpeedCommand.
#include <gtest/gtest.h>

#include <vector>

#include "sim_host/host_sim/command_watchdog.hpp"

namespace gw::sim {
namespace {

TEST(CommandWatchdog, FallbackAfterTheTimeoutUntilCommandsComeAgain) {
  CommandWatchdog w(2, 0.01);
  ASSERT_EQ(w.timeout_ticks(), 5);  // 50 ms of 10 ms ticks
  std::vector<double> cmd = {0.5, 0.5};
  std::vector<EcuReport> rep(2);
  w.on_release();
  for (long t = 0; t < 5; ++t) {
    w.on_command(0, t);  // vehicle 1 commands every tick, vehicle 2 never
    w.apply(t, cmd, rep);
  }
  EXPECT_EQ(cmd[0], 0.5);
  EXPECT_EQ(cmd[1], 0.5);  // 4 ticks without a command: still within the timeout
  w.apply(5, cmd, rep);    // vehicle 1's last command was tick 4
  EXPECT_EQ(cmd[0], 0.5);
  EXPECT_EQ(cmd[1], kCommandLostDecelMps2);
  EXPECT_EQ(rep[0].command_lost_ticks, 0);
  EXPECT_EQ(rep[1].command_lost_ticks, 1);
  w.on_command(1, 6);
  cmd[1] = 0.2;
  w.apply(6, cmd, rep);
  EXPECT_EQ(cmd[1], 0.2);
  EXPECT_EQ(rep[1].command_lost_ticks, 1);
}

TEST(CommandWatchdog, TimeoutIsAtLeastOneTick) {
  EXPECT_EQ(CommandWatchdog(1, 1.0).timeout_ticks(), 1);  // 50 ms of 1 s ticks would round to 0
}

}  // namespace
}  // namespace gw::sim

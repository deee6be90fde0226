// TickBarrier: the lockstep tick of a channel completes on EcuTickDone plus the frames it
// counts, in whatever order the bus delivers them.
#include <gtest/gtest.h>

#include "sim_host/host_sim/tick_barrier.hpp"

namespace gw::sim {
namespace {

TEST(TickBarrier, InOrderCompletesOnTheTickDone) {
  TickBarrier b;
  b.on_frame();  // SpeedCommand
  b.on_frame();  // EcuStatus
  EXPECT_FALSE(b.complete());
  b.on_tick_done(2);
  EXPECT_TRUE(b.complete());
}

TEST(TickBarrier, TickDoneFirstWaitsForTheFramesItCounts) {
  TickBarrier b;
  b.on_tick_done(2);  // overtook its frames (arbitration, SMP vcan)
  EXPECT_TRUE(b.tick_done_seen());
  EXPECT_FALSE(b.complete());
  b.on_frame();
  EXPECT_FALSE(b.complete());
  EXPECT_EQ(b.received(), 1U);
  b.on_frame();
  EXPECT_TRUE(b.complete());
}

TEST(TickBarrier, FramesWithoutTheTickDoneNeverComplete) {
  TickBarrier b;
  for (int i = 0; i < 10; ++i) b.on_frame();
  EXPECT_FALSE(b.complete());
  EXPECT_FALSE(b.tick_done_seen());
}

}  // namespace
}  // namespace gw::sim

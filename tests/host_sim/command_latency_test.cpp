// CommandLatency: one sample per answered VehicleState, timed from the oldest unanswered one;
// commands with no state before them (Hold ticks, a second command) are not timed.
#include <gtest/gtest.h>

#include "sim_host/host_sim/command_latency.hpp"

namespace gw::sim {
namespace {

TEST(CommandLatency, TimesEachStateToTheNextCommandPerVehicle) {
  CommandLatency l(2);
  l.on_command(0, 1'000);  // nothing sent yet: not timed
  EXPECT_EQ(l.all().count(), 0U);
  l.on_state_sent(0, 10'000);
  l.on_state_sent(1, 10'000);
  l.on_command(0, 13'000);  // 3 µs
  l.on_command(0, 14'000);  // a second command answers nothing
  EXPECT_EQ(l.by_node()[0].count(), 1U);
  EXPECT_EQ(l.by_node()[0].max(), 3'000U);
  // Vehicle 1 misses a tick: its command is timed from the first unanswered state.
  l.on_state_sent(1, 20'000);
  l.on_command(1, 25'000);
  EXPECT_EQ(l.by_node()[1].count(), 1U);
  EXPECT_EQ(l.by_node()[1].max(), 15'000U);
  EXPECT_EQ(l.all().count(), 2U);
  EXPECT_EQ(l.all().min(), 3'000U);
  EXPECT_EQ(l.all().max(), 15'000U);
  l.on_command(5, 30'000);  // no such vehicle: ignored
  EXPECT_EQ(l.all().count(), 2U);
}

}  // namespace
}  // namespace gw::sim

// SyncClient: Run / Hold / Stop from the last SimSync, tick gaps, late host ticks counted once
// per episode of kLateSyncReleases stale Run releases; NodeMode: the DBC Mode and beacon Role
// of each node state.
#include <gtest/gtest.h>

#include "firmware/ecu_node/node_mode.hpp"
#include "firmware/ecu_node/sync_client.hpp"

namespace gw::fw {
namespace {

dbc::SimSync sync(std::uint32_t tick, dbc::SimSyncCommand c, std::uint8_t period_ms = 10) {
  dbc::SimSync m;
  m.tick = tick;
  m.command = c;
  m.period_ms = period_ms;
  return m;
}

TEST(SyncClient, RunHoldStopGapsAndLateHostTicks) {
  SyncClient s;
  EXPECT_FALSE(s.seen());
  EXPECT_FALSE(s.on_release().run);  // nothing seen: a Hold release
  EXPECT_DOUBLE_EQ(s.period_s(), 0.01);
  s.on_sync(sync(0, dbc::SimSyncCommand::hold, 20));
  EXPECT_EQ(s.period_ms(), 20U);
  EXPECT_FALSE(s.on_release().run);
  EXPECT_FALSE(s.run_seen());
  s.on_sync(sync(0, dbc::SimSyncCommand::run));
  SyncClient::ReleaseTick t = s.on_release();
  EXPECT_TRUE(t.run);
  EXPECT_EQ(t.tick, 0U);
  EXPECT_TRUE(s.run_seen());
  s.on_sync(sync(1, dbc::SimSyncCommand::run));
  EXPECT_EQ(s.on_release().tick, 1U);
  EXPECT_EQ(s.counters().tick_gaps, 0U);
  // The host skips tick 2: one gap.
  s.on_sync(sync(3, dbc::SimSyncCommand::run));
  (void)s.on_release();
  EXPECT_EQ(s.counters().tick_gaps, 1U);
  // No new tick for one release: ordinary jitter; for two: one late host tick, reported once.
  t = s.on_release();
  EXPECT_FALSE(t.host_late);
  t = s.on_release();
  EXPECT_TRUE(t.host_late);
  t = s.on_release();
  EXPECT_FALSE(t.host_late);
  EXPECT_EQ(s.counters().sync_late, 1U);
  // The tick comes: the episode ends; a new one counts again.
  s.on_sync(sync(4, dbc::SimSyncCommand::run));
  (void)s.on_release();
  (void)s.on_release();
  EXPECT_TRUE(s.on_release().host_late);
  EXPECT_EQ(s.counters().sync_late, 2U);
  EXPECT_EQ(s.counters().tick_gaps, 1U);
  s.on_sync(sync(5, dbc::SimSyncCommand::stop));
  EXPECT_TRUE(s.stop());
  EXPECT_FALSE(s.run());
}

TEST(NodeMode, OneMappingToTheDbcModeAndRole) {
  using M = dbc::Mode;
  EXPECT_EQ(node_mode(PlanPhase::failed, false, DriveMode::leader, CaccMode::cacc), M::safe_stop);
  EXPECT_EQ(node_mode(PlanPhase::planning, false, DriveMode::leader, CaccMode::cacc), M::standby);
  EXPECT_EQ(node_mode(PlanPhase::planning, true, DriveMode::leader, CaccMode::cacc), M::acc);
  EXPECT_EQ(node_mode(PlanPhase::ready, false, DriveMode::leader, CaccMode::acc), M::dp_tracking);
  EXPECT_EQ(node_mode(PlanPhase::ready, false, DriveMode::follower, CaccMode::cacc), M::cacc);
  EXPECT_EQ(node_mode(PlanPhase::ready, false, DriveMode::follower, CaccMode::cacc_hold), M::cacc);
  EXPECT_EQ(node_mode(PlanPhase::ready, false, DriveMode::follower, CaccMode::acc), M::acc);
  EXPECT_EQ(not_ready_mode(PlanPhase::failed), M::safe_stop);
  EXPECT_EQ(not_ready_mode(PlanPhase::ready), M::standby);
  EXPECT_EQ(beacon_role(M::dp_tracking), dbc::Role::leader);
  EXPECT_EQ(beacon_role(M::cacc), dbc::Role::follower);
  EXPECT_EQ(beacon_role(M::acc), dbc::Role::acc_fallback);
  EXPECT_EQ(beacon_role(M::standby), dbc::Role::standby);
  EXPECT_EQ(beacon_role(M::safe_stop), dbc::Role::standby);
}

}  // namespace
}  // namespace gw::fw

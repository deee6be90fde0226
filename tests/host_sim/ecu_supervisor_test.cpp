// EcuSupervisor: the restarts and stalls the fault seam asks for, what the host saw after
// them, and the real-time heartbeat (silent nodes), on a clock the test moves.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "sim_host/host_sim/ecu_supervisor.hpp"
#include "tests/host_sim/fake_host_clock.hpp"

namespace gw::sim {
namespace {

using testing::FakeHostClock;

// A fault seam that only restarts or stalls: `restart_node` / `stall_node` once at or after
// the given simulated time.
class ProcessFaults final : public FrameFaults {
 public:
  int restart_node = 0, stall_node = 0;
  double restart_t_s = 0.0, stall_t_s = 0.0, stall_length_ms = 0.0;

  void on_release() override {}
  void down(std::size_t, const hal::CanFrame& f, long, double, std::vector<hal::CanFrame>& out) override { out.push_back(f); }
  void down_due(std::size_t, long, double, std::vector<hal::CanFrame>&) override {}
  void up(std::size_t, const hal::CanFrame& f, long, double, std::vector<hal::CanFrame>& out) override { out.push_back(f); }
  void up_due(std::size_t, long, std::vector<hal::CanFrame>&) override {}
  bool v2v_lost(std::size_t, double) override { return false; }
  void radar(std::size_t, double, bool&, double&) override {}
  int restart_due(double t_s) override { return once(restart_node, t_s >= restart_t_s); }
  int stall_due(double t_s) override { return once(stall_node, t_s >= stall_t_s); }
  double stall_ms() const override { return stall_length_ms; }

 private:
  static int once(int& node, bool due) { return due ? std::exchange(node, 0) : 0; }
};

struct Calls {
  std::vector<int> restarted;
  std::vector<std::pair<int, bool>> paused;
};

HostHooks recording_hooks(Calls& c) {
  HostHooks h;
  h.restart_node = [&c](int node) { c.restarted.push_back(node); };
  h.pause_node = [&c](int node, bool stop) { c.paused.emplace_back(node, stop); };
  return h;
}

std::vector<EcuReport> reports(std::size_t n, int mode) {
  std::vector<EcuReport> r(n);
  for (auto& e : r) e.mode = mode;
  return r;
}

TEST(EcuSupervisor, RestartDueIsDoneOnceAndWhatFollowsIsRecorded) {
  FakeHostClock clock;
  ProcessFaults faults;
  faults.restart_node = 2;
  faults.restart_t_s = 1.0;
  Calls calls;
  const HostHooks hooks = recording_hooks(calls);
  EcuSupervisor s(3, false, 1.0, &faults, hooks, clock);
  s.start();
  const auto rep = reports(3, static_cast<int>(dbc::Mode::cacc));
  s.between_ticks(0.99, rep);
  EXPECT_TRUE(calls.restarted.empty());
  s.between_ticks(1.0, rep);
  s.between_ticks(1.01, rep);
  EXPECT_EQ(calls.restarted, std::vector<int>{2});
  ASSERT_EQ(s.restarts().size(), 1U);
  EXPECT_EQ(s.restarts()[0].node, 2);
  EXPECT_DOUBLE_EQ(s.restarts()[0].t_s, 1.0);
  EXPECT_EQ(s.restarts()[0].mode_before, static_cast<int>(dbc::Mode::cacc));
  s.on_status(0, dbc::Mode::acc, 1.05);  // another node: not this restart's
  s.on_status(1, dbc::Mode::standby, 1.1);
  s.on_status(1, dbc::Mode::acc, 1.2);
  s.on_status(1, dbc::Mode::dp_tracking, 1.5);
  s.on_status(1, dbc::Mode::dp_tracking, 1.6);
  const RestartRecord& r = s.restarts()[0];
  EXPECT_DOUBLE_EQ(r.first_status_t_s, 1.1);
  EXPECT_DOUBLE_EQ(r.controlled_t_s, 1.2);
  EXPECT_DOUBLE_EQ(r.plan_t_s, 1.5);
}

TEST(EcuSupervisor, WithoutFaultsOrHooksNothingIsDone) {
  FakeHostClock clock;
  ProcessFaults faults;
  faults.restart_node = 1;
  faults.stall_node = 1;
  const HostHooks none;
  EcuSupervisor no_faults(2, true, 1.0, nullptr, none, clock);
  no_faults.start();
  no_faults.between_ticks(5.0, reports(2, 0));
  EcuSupervisor no_hooks(2, true, 1.0, &faults, none, clock);  // the transport cannot restart or stall
  no_hooks.start();
  no_hooks.between_ticks(5.0, reports(2, 0));
  no_hooks.between_ticks(5.01, reports(2, 0));
  EXPECT_TRUE(no_hooks.restarts().empty());
  EXPECT_TRUE(no_hooks.stalls().empty());
  EXPECT_TRUE(no_hooks.dead().empty());
}

TEST(EcuSupervisor, RealTimeHeartbeatNamesTheSilentNodes) {
  FakeHostClock clock;
  const HostHooks hooks;
  EcuSupervisor s(3, true, 1.0, nullptr, hooks, clock);
  s.start();
  clock.advance_ns(900'000'000);
  EXPECT_TRUE(s.silent().empty());
  s.on_tick_done(1, 0.9, 0.01);  // node 2 is heard from
  clock.advance_ns(200'000'000);  // 1.1 s since the start, 0.2 s since node 2's EcuTickDone
  const auto silent = s.silent();
  ASSERT_EQ(silent.size(), 2U);
  EXPECT_EQ(silent[0].node, 1);
  EXPECT_EQ(silent[1].node, 3);
  EXPECT_EQ(silent[0].why, "no EcuTickDone for 1.0 s");
}

TEST(EcuSupervisor, LockstepHasNoHeartbeat) {
  FakeHostClock clock;
  const HostHooks hooks;
  EcuSupervisor s(2, false, 1.0, nullptr, hooks, clock);
  s.start();
  clock.advance_ns(60'000'000'000);
  EXPECT_TRUE(s.silent().empty());
}

TEST(EcuSupervisor, RealTimeRestartHasAGraceUntilItsFirstTickDone) {
  FakeHostClock clock;
  ProcessFaults faults;
  faults.restart_node = 1;
  Calls calls;
  const HostHooks hooks = recording_hooks(calls);
  EcuSupervisor s(1, true, 1.0, &faults, hooks, clock);
  s.start();
  s.between_ticks(0.0, reports(1, 0));
  clock.advance_ns(static_cast<std::uint64_t>((kRestartGraceS - 0.5) * 1e9));
  EXPECT_TRUE(s.silent().empty());  // starting up: not silent yet
  clock.advance_ns(1'000'000'000);
  EXPECT_EQ(s.silent().size(), 1U);  // the grace is over
  s.on_tick_done(0, 5.5, 0.01);
  EXPECT_TRUE(s.silent().empty());
}

TEST(EcuSupervisor, StallStopsThenContinuesTheProcessAndCountsWhatItMissed) {
  FakeHostClock clock;
  ProcessFaults faults;
  faults.stall_node = 3;
  faults.stall_t_s = 2.0;
  faults.stall_length_ms = 300.0;
  Calls calls;
  const HostHooks hooks = recording_hooks(calls);
  EcuSupervisor s(3, true, 0.1, &faults, hooks, clock);
  s.start();
  const auto rep = reports(3, 0);
  s.between_ticks(2.0, rep);
  ASSERT_EQ(calls.paused.size(), 1U);
  EXPECT_EQ(calls.paused[0], std::make_pair(3, true));
  clock.advance_ns(200'000'000);  // 200 ms of the 300: still stopped, and not "silent"
  s.on_tick_done(0, 2.1, 0.01);
  s.on_tick_done(1, 2.1, 0.01);
  s.between_ticks(2.1, rep);
  EXPECT_EQ(calls.paused.size(), 1U);
  EXPECT_TRUE(s.silent().empty());
  clock.advance_ns(150'000'000);  // 350 ms
  s.on_tick_done(0, 2.2, 0.01);
  s.on_tick_done(1, 2.2, 0.01);
  s.between_ticks(2.2, rep);
  ASSERT_EQ(calls.paused.size(), 2U);
  EXPECT_EQ(calls.paused[1], std::make_pair(3, false));
  ASSERT_EQ(s.stalls().size(), 1U);
  EXPECT_DOUBLE_EQ(s.stalls()[0].stopped_ms, 350.0);
  EXPECT_DOUBLE_EQ(s.stalls()[0].resumed_t_s, 2.2);
  EXPECT_TRUE(s.silent().empty());  // a fresh heartbeat window from the SIGCONT
  s.on_tick_done(2, 2.25, 0.01);
  EXPECT_DOUBLE_EQ(s.stalls()[0].back_t_s, 2.25);
  EXPECT_EQ(s.stalls()[0].missed_ticks, 25);
}

TEST(EcuSupervisor, FinishContinuesAProcessStillStopped) {
  FakeHostClock clock;
  ProcessFaults faults;
  faults.stall_node = 1;
  faults.stall_length_ms = 10'000.0;
  Calls calls;
  const HostHooks hooks = recording_hooks(calls);
  EcuSupervisor s(2, true, 1.0, &faults, hooks, clock);
  s.start();
  s.between_ticks(0.0, reports(2, 0));
  clock.advance_ns(40'000'000);
  s.finish();
  ASSERT_EQ(calls.paused.size(), 2U);
  EXPECT_EQ(calls.paused[1], std::make_pair(1, false));
  EXPECT_DOUBLE_EQ(s.stalls()[0].stopped_ms, 40.0);
  EXPECT_LT(s.stalls()[0].resumed_t_s, 0.0);  // never continued during the run
  s.finish();  // nothing stalled any more
  EXPECT_EQ(calls.paused.size(), 2U);
}

TEST(EcuSupervisor, DeadNodesComeFromTheTransportsCheck) {
  FakeHostClock clock;
  HostHooks hooks;
  hooks.check_nodes = [] { return std::vector<NodeFailure>{{2, "exited with status 1"}}; };
  EcuSupervisor s(2, false, 1.0, nullptr, hooks, clock);
  const auto dead = s.dead();
  ASSERT_EQ(dead.size(), 1U);
  EXPECT_EQ(dead[0].node, 2);
  EXPECT_EQ(dead[0].why, "exited with status 1");
}

}  // namespace
}  // namespace gw::sim

// Zero heap after init for the whole ECU: two EcuNodes (leader, follower) run through a
// paper-II-like schedule — Hold ticks with DP slices, the leader's plan sent to the follower by
// ISO-TP, Run ticks with fresh beacons (CACC) then none (ACC fallback), a frame with a bad
// E2E CRC and a wrong DLC, and a SPaT change that makes the leader re-plan (DP slices again) —
// with the heap guard armed around every EcuNode::service() call. The test fails on the first
// allocation and prints where it came from. And the guard itself: an allocating test task is
// caught and named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "firmware/ecu_node/ecu_node.hpp"
#include "hal/posix/posix_clock.hpp"
#include "sim_host/heap_guard/heap_guard.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/ecu_node/test_host.hpp"

namespace gw::fw {
namespace {

using test::TestChannel;

std::string scenario_path() {
  const char* src = std::getenv("GREENWAVE_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/tests/ecu_node/short_route.toml";
}

hal::CanFrame with_id(hal::CanFrame f, std::uint32_t id) {
  f.id = id;
  return f;
}

}  // namespace

std::vector<int>* volatile g_sink = nullptr;

// A task body that allocates (what the guard must catch); external linkage, so that the
// backtrace names it.
__attribute__((noinline)) void allocating_test_task() { g_sink = new std::vector<int>(32, 1); }

namespace {

TEST(HeapGuard, AnAllocatingTaskIsCaughtAndNamed) {
  sim::heap_guard::reset();
  sim::heap_guard::arm();
  allocating_test_task();
  sim::heap_guard::disarm();
  delete g_sink;
  EXPECT_EQ(sim::heap_guard::allocations(), 2U);  // the vector object and its buffer
  const std::string first = sim::heap_guard::first_allocation();
  std::printf("first allocation: %s\n", first.c_str());
  EXPECT_NE(first.find("(24)"), std::string::npos) << first;  // sizeof(std::vector<int>)
  EXPECT_NE(first.find("allocating_test_task"), std::string::npos) << first;
  // Not armed: not counted.
  sim::heap_guard::reset();
  auto* p = new int(3);
  delete p;
  EXPECT_EQ(sim::heap_guard::allocations(), 0U);
}

TEST(HeapGuard, MallocFamilyIsCounted) {
  sim::heap_guard::reset();
  sim::heap_guard::arm();
  void* a = std::malloc(10);
  a = std::realloc(a, 100);
  void* c = nullptr;
  ASSERT_EQ(posix_memalign(&c, 64, 128), 0);
  sim::heap_guard::disarm();
  std::free(a);
  std::free(c);
  EXPECT_EQ(sim::heap_guard::allocations(), 3U);
  EXPECT_EQ(sim::heap_guard::bytes(), 10U + 100U + 128U);
  EXPECT_NE(sim::heap_guard::first_allocation().find("(10)"), std::string::npos);
}

struct Platoon {
  gw::sim::Scenario scen = gw::sim::load_scenario(scenario_path());
  hal::PosixClock clock;
  TestChannel ch1{"ecu_heap_1"};
  TestChannel ch2{"ecu_heap_2"};
  std::unique_ptr<EcuNode> n1 = std::make_unique<EcuNode>();
  std::unique_ptr<EcuNode> n2 = std::make_unique<EcuNode>();
  EcuCalibration cal1 = gw::sim::make_ecu_calibration(scen, 0);
  EcuCalibration cal2 = gw::sim::make_ecu_calibration(scen, 1);
  std::vector<hal::CanFrame> to1, to2;

  Platoon() {
    n1->init(cal1, ch1.ecu_port(), ch1.ecu_clock());
    n2->init(cal2, ch2.ecu_port(), ch2.ecu_clock());
    to1.reserve(64);
    to2.reserve(64);
  }

  // The firmware's part of a tick, armed: the test's own (host) work is not counted.
  void service_both() {
    sim::heap_guard::arm();
    const int a = n1->service();
    const int b = n2->service();
    sim::heap_guard::disarm();
    ASSERT_EQ(a, 1);
    ASSERT_EQ(b, 1);
  }

  // The host's relay of the plan channels (as in tests/ecu_node/ecu_node_plan_test.cpp).
  void relay() {
    for (const auto& f : ch1.drain())
      if (f.id == dbc::IsoTpPlanTx::kId) to2.push_back(with_id(f, dbc::IsoTpPlanRx::kId));
    for (const auto& f : ch2.drain()) {
      if (f.id == dbc::IsoTpPlanRxFc::kId) to1.push_back(with_id(f, dbc::IsoTpPlanTxFc::kId));
      if (f.id == dbc::IsoTpPlanTx::kId && (f.data[0] & 0xF0U) == 0x10U) {
        hal::CanFrame fc;  // the last vehicle's plan: the host answers its FF (CTS, BS 0)
        fc.id = dbc::IsoTpPlanTxFc::kId;
        fc.len = 8;
        const std::uint8_t b[8] = {0x30, 0x00, 0x00, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC};
        for (int i = 0; i < 8; ++i) fc.data[i] = b[i];
        to2.push_back(fc);
      }
    }
  }

  void spat(TestChannel& ch, double t, double red_s) {
    dbc::SpatLight0 m;
    const bool green = std::fmod(t, 40.0 + red_s) < 40.0;
    m.phase = green ? dbc::Phase::green : dbc::Phase::red;
    m.time_to_change = green ? 40.0 - std::fmod(t, 40.0 + red_s) : 0.0;
    m.stop_line_position = 200;
    m.green_duration = 40.0;
    m.red_duration = red_s;
    hal::CanFrame f;
    ASSERT_EQ(ch.enc.encode_spat_light(0, m, f), dbc::Status::ok);
    ch.send(f);
  }

  void tick(std::uint32_t n, dbc::SimSyncCommand cmd, bool beacon, bool bad_frames, double red_s) {
    const double gap = cal1.s0_m - cal2.s0_m - cal2.predecessor_length_m;
    ch1.state(cal1.s0_m, 0, 0);
    ch1.radar(false, 0, 0);
    ch2.state(cal2.s0_m, 0, 0);
    ch2.radar(true, gap, 0);
    if (cmd == dbc::SimSyncCommand::run && n % 10 == 0) {
      spat(ch1, n * 0.01, red_s);
      spat(ch2, n * 0.01, 30.0);
    }
    if (beacon) ch2.beacon(0.0, 0.0, 0.0, cal1.s0_m);
    if (bad_frames) {
      dbc::VehicleState vs;
      vs.position = cal2.s0_m;
      hal::CanFrame bad = ch2.frame(vs);
      bad.data[0] ^= 0x5A;  // E2E CRC wrong
      ch2.send(bad);
      hal::CanFrame short_dlc = ch2.frame(vs);
      short_dlc.len = 5;
      ch2.send(short_dlc);
    }
    for (const auto& f : to1) ch1.send(f);
    for (const auto& f : to2) ch2.send(f);
    to1.clear();
    to2.clear();
    ch1.sync(n, cmd);
    ch2.sync(n, cmd);
    service_both();
    relay();
  }
};

TEST(EcuHeap, WholeEcuRunsWithoutAnAllocationAfterInit) {
  Platoon p;
  sim::heap_guard::reset();
  std::uint32_t h = 0;
  for (; h < 3000 && !(p.n1->ready() && p.n2->ready() && p.n2->counters().plan_tx_ok == 1U); ++h) {
    p.tick(h, dbc::SimSyncCommand::hold, false, false, 30.0);
    ASSERT_EQ(sim::heap_guard::allocations(), 0U) << "Hold tick " << h << ": " << sim::heap_guard::first_allocation();
  }
  ASSERT_TRUE(p.n1->ready());
  ASSERT_TRUE(p.n2->ready());
  ASSERT_EQ(p.n2->counters().plan_rx_ok, 1U);  // the plan transfer ran
  ASSERT_GT(p.n1->task_stats(TaskId::dp_slice).count, 0U);
  bool saw_cacc = false;
  for (std::uint32_t n = 0; n < 400; ++n) {
    // Beacons for 1 s (CACC), then none (ACC after the 1 s timeout); bad frames at 0.5 s;
    // at 2 s the leader's SPaT says red is 35 s: it re-plans (DP slices while running).
    const bool beacon = n < 100 && n % 10 == 0;
    p.tick(n, dbc::SimSyncCommand::run, beacon, n == 50, n >= 200 ? 35.0 : 30.0);
    ASSERT_EQ(sim::heap_guard::allocations(), 0U) << "Run tick " << n << ": " << sim::heap_guard::first_allocation();
    if (n == 60) saw_cacc = p.n2->last_outputs().cacc_mode == CaccMode::cacc;
  }
  // Every path was taken.
  EXPECT_TRUE(saw_cacc);
  EXPECT_EQ(p.n2->last_outputs().cacc_mode, CaccMode::acc);
  EXPECT_GE(p.n2->decoder().drops(DropReason::bad_crc), 1U);
  EXPECT_GE(p.n2->decoder().total_drops(), 2U);
  EXPECT_EQ(p.n1->counters().spat_changes, 1U);
  EXPECT_GT(p.n1->task_stats(TaskId::dp_slice).count, p.n1->counters().dp_releases - 1U);
  EXPECT_EQ(sim::heap_guard::allocations(), 0U) << sim::heap_guard::first_allocation();
}

}  // namespace
}  // namespace gw::fw

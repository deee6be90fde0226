// Planning phase over the bus: node 1 plans and sends its table by ISO-TP through a test
// relay (the host's job: 0x602 on channel 1 → 0x600 on channel 2, FC 0x601 on channel 2 →
// 0x603 on channel 1); node 2 decides its role from it, exactly as an EcuApp fed the same
// (quantised) profile does. Then node 2 runs: fresh beacons → CACC, stale → ACC.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "firmware/ecu_node/ecu_node.hpp"
#include "firmware/app/profile_table.hpp"
#include "hal/posix/posix_clock.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/ecu_node/test_host.hpp"

namespace gw::fw {
namespace {

using test::TestChannel;
using test::unpack_all;

std::string scenario_path() {
  const char* src = std::getenv("GREENWAVE_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/tests/ecu_node/short_route.toml";
}

hal::CanFrame with_id(hal::CanFrame f, std::uint32_t id) {
  f.id = id;
  return f;
}

struct TwoNodes {
  gw::sim::Scenario scen = gw::sim::load_scenario(scenario_path());
  hal::PosixClock clock;
  TestChannel ch1{"ecu_node_plan_1"};
  TestChannel ch2{"ecu_node_plan_2"};
  std::unique_ptr<EcuNode> n1 = std::make_unique<EcuNode>();
  std::unique_ptr<EcuNode> n2 = std::make_unique<EcuNode>();
  EcuCalibration cal1 = gw::sim::make_ecu_calibration(scen, 0);
  EcuCalibration cal2 = gw::sim::make_ecu_calibration(scen, 1);
  std::vector<hal::CanFrame> to1, to2;  // relayed frames due on the next tick
  int iso_frames_1to2 = 0;
  int max_iso_per_tick = 0;
  // Faults of the relay: the next this many First Frames 1 → 2 / flow controls 2 → 1 are lost.
  int drop_ff_1to2 = 0;
  int drop_fc_2to1 = 0;
  int ff_1to2 = 0;  // First Frames relayed 1 → 2

  TwoNodes() {
    n1->init(cal1, ch1.ecu_port(), ch1.ecu_clock());
    n2->init(cal2, ch2.ecu_port(), ch2.ecu_clock());
  }

  // One Hold tick on both channels, then the relay of what the nodes sent.
  void hold_tick(std::uint32_t h) {
    ch1.state(cal1.s0_m, 0, 0);
    ch1.radar(false, 0, 0);
    for (const auto& f : to1) ch1.send(f);
    ch1.sync(h, dbc::SimSyncCommand::hold);
    ch2.state(cal2.s0_m, 0, 0);
    ch2.radar(true, cal1.s0_m - cal2.s0_m - cal2.predecessor_length_m, 0);
    for (const auto& f : to2) ch2.send(f);
    ch2.sync(h, dbc::SimSyncCommand::hold);
    to1.clear();
    to2.clear();
    ASSERT_EQ(n1->service(), 1);
    ASSERT_EQ(n2->service(), 1);
    int iso = 0;
    for (const auto& f : ch1.drain()) {
      if (f.id == dbc::IsoTpPlanTx::kId) {
        const bool ff = (f.data[0] & 0xF0U) == 0x10U;
        if (ff && drop_ff_1to2 > 0) {
          --drop_ff_1to2;
          continue;
        }
        ff_1to2 += ff ? 1 : 0;
        to2.push_back(with_id(f, dbc::IsoTpPlanRx::kId));
        ++iso;
      }
    }
    iso_frames_1to2 += iso;
    if (iso > max_iso_per_tick) max_iso_per_tick = iso;
    for (const auto& f : ch2.drain()) {
      if (f.id == dbc::IsoTpPlanRxFc::kId) {
        if (drop_fc_2to1 > 0) {
          --drop_fc_2to1;
          continue;
        }
        to1.push_back(with_id(f, dbc::IsoTpPlanTxFc::kId));
      }
      // Node 2 is the last vehicle here: the host answers its FF itself (CTS, BS 0, STmin 0).
      if (f.id == dbc::IsoTpPlanTx::kId && (f.data[0] & 0xF0U) == 0x10U) {
        hal::CanFrame fc;
        fc.id = dbc::IsoTpPlanTxFc::kId;
        fc.len = 8;
        const std::uint8_t b[8] = {0x30, 0x00, 0x00, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC};
        for (int i = 0; i < 8; ++i) fc.data[i] = b[i];
        to2.push_back(fc);
      }
    }
  }
};

TEST(EcuNodePlan, TwoNodesTransferThePlanAndTheFollowerDecides) {
  TwoNodes t;
  std::uint32_t h = 0;
  for (; h < 3000 && !(t.n1->ready() && t.n2->ready() && t.n2->counters().plan_tx_ok == 1U); ++h) t.hold_tick(h);
  ASSERT_TRUE(t.n1->ready());
  ASSERT_TRUE(t.n2->ready());
  std::printf("planning phase: %u Hold ticks, %d ISO-TP frames 1→2 (max %d per tick)\n", h, t.iso_frames_1to2,
              t.max_iso_per_tick);

  // Node 1's plan arrived intact (CRC-checked) and exactly once.
  const MotionProfile& own1 = t.n1->app().own_profile();
  EXPECT_EQ(t.n1->counters().plan_tx_ok, 1U);
  EXPECT_EQ(t.n2->counters().plan_rx_ok, 1U);
  EXPECT_EQ(t.n2->counters().plan_rx_bad, 0U);
  ASSERT_TRUE(t.n2->has_predecessor_profile());
  const MotionProfile& got = t.n2->predecessor_profile();
  ASSERT_EQ(got.point_count, own1.point_count);
  // FF (escape form for > 4095 B, 2 data bytes) + CFs of 7 bytes: 20 + 6n + 4 bytes in all.
  const auto bytes = static_cast<int>(serialized_table_size(own1.point_count));
  EXPECT_EQ(t.iso_frames_1to2, 1 + (bytes - (bytes > 4095 ? 2 : 6) + 6) / 7);
  EXPECT_LE(t.max_iso_per_tick, static_cast<int>(kPlanCfPerTick));
  for (int k = 0; k < own1.point_count; k += 7) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_NEAR(got.v_mps[i], own1.v_mps[i], 0.0005 + 1e-9);  // 1 mm/s LSB
    EXPECT_NEAR(got.a_mps2[i], own1.a_mps2[i], 0.0005 + 1e-9);
  }

  // Node 2's decision is the one an EcuApp makes from that same table.
  ASSERT_NE(t.n1->app().active_table(), nullptr);
  auto quantised = std::make_unique<MotionProfile>();
  profile_from_table(*t.n1->app().active_table(), *quantised);
  // Bit for bit what the in-process run hands the successor.
  EXPECT_EQ(got.t_s[77], quantised->t_s[77]);
  EXPECT_EQ(got.v_mps[123], quantised->v_mps[123]);
  auto ref = std::make_unique<EcuApp>();
  ref->init(t.cal2);
  for (;;) {
    const PlanPhase phase = ref->plan_step(quantised.get(), 1000);
    if (phase != PlanPhase::planning && phase != PlanPhase::waiting_for_predecessor) break;
  }
  std::printf("node 2: leader %d reason %d cond1 ok %d cond2 ok %d avg eff %.4f\n", t.n2->app().decision().leader,
              static_cast<int>(t.n2->app().decision().reason), t.n2->app().decision().condition1_ok,
              t.n2->app().decision().condition2_ok, t.n2->app().decision().avg_motor_eff);
  EXPECT_EQ(ref->drive_mode(), t.n2->app().drive_mode());
  EXPECT_EQ(ref->decision().reason, t.n2->app().decision().reason);
  EXPECT_DOUBLE_EQ(ref->decision().avg_motor_eff, t.n2->app().decision().avg_motor_eff);
  EXPECT_EQ(ref->own_profile().point_count, t.n2->app().own_profile().point_count);
  EXPECT_EQ(ref->own_profile().t_s[50], t.n2->app().own_profile().t_s[50]);

  // Run node 2: beacons every 10 ticks for 50 ticks, then none for 150 ticks (1.5 s > the
  // 1.0 s beacon timeout of the scenario).
  const double gap = t.cal1.s0_m - t.cal2.s0_m - t.cal2.predecessor_length_m;
  CaccMode mode_at_45 = CaccMode::acc;
  dbc::Mode cmd_mode_last = dbc::Mode::standby;
  for (std::uint32_t n = 0; n < 200; ++n) {
    t.ch2.state(t.cal2.s0_m, 0, 0);
    t.ch2.radar(true, gap, 0);
    if (n < 50 && n % 10 == 0) t.ch2.beacon(0.0, 0.0, 0.0, t.cal1.s0_m);
    t.ch2.sync(n, dbc::SimSyncCommand::run);
    ASSERT_EQ(t.n2->service(), 1);
    const auto cmd = unpack_all<dbc::SpeedCommand>(t.ch2.drain());
    ASSERT_EQ(cmd.size(), 1U);
    cmd_mode_last = cmd[0].mode;
    if (n == 45) mode_at_45 = t.n2->last_outputs().cacc_mode;
  }
  ASSERT_EQ(t.n2->app().drive_mode(), DriveMode::follower);  // a short route: it can follow
  EXPECT_EQ(t.n2->counters().beacons_received, 5U);
  EXPECT_EQ(mode_at_45, CaccMode::cacc);  // beacon of tick 40, age 0.06 s ≤ hold 0.3 s
  EXPECT_EQ(t.n2->last_outputs().cacc_mode, CaccMode::acc);  // age at tick 199: 1.6 s > 1.0 s
  EXPECT_EQ(cmd_mode_last, dbc::Mode::acc);
}

// The plan transfer's restart (kPlanTxRetry): node 2's flow control to the first FF is lost,
// so node 1's sender ends with N_TIMEOUT_Bs after 1 s (100 Hold ticks) while node 2 waits for
// CFs; 100 ms later node 1 sends the table again from its FF, node 2 (its half reception
// ended by N_Cr meanwhile) takes the new one, and the table arrives intact, once.
TEST(EcuNodePlan, LostFlowControlIsRetriedAndTheTableArrivesIntact) {
  TwoNodes t;
  t.drop_fc_2to1 = 1;
  std::uint32_t h = 0;
  for (; h < 3000 && !(t.n1->ready() && t.n2->ready() && t.n2->counters().plan_tx_ok == 1U); ++h) t.hold_tick(h);
  ASSERT_TRUE(t.n2->ready());
  EXPECT_EQ(t.drop_fc_2to1, 0);
  EXPECT_EQ(t.ff_1to2, 2);
  const PlanTransferCounters& tx = t.n1->counters();
  EXPECT_EQ(tx.plan_tx_started, 1U);
  EXPECT_EQ(tx.plan_tx_retries, 1U);
  EXPECT_EQ(tx.plan_tx_ok, 1U);
  EXPECT_EQ(tx.plan_tx_failed, 0U);
  EXPECT_EQ(t.n2->counters().plan_rx_ok, 1U);
  EXPECT_EQ(t.n2->counters().plan_rx_bad, 0U);
  EXPECT_EQ(t.n2->counters().plan_rx_isotp_errors, 1U);  // the half reception's N_Cr
  const MotionProfile& own1 = t.n1->app().own_profile();
  const MotionProfile& got = t.n2->predecessor_profile();
  ASSERT_EQ(got.point_count, own1.point_count);
  auto quantised = std::make_unique<MotionProfile>();
  profile_from_table(*t.n1->app().active_table(), *quantised);
  for (int k = 0; k < got.point_count; ++k) {
    const auto i = static_cast<std::size_t>(k);
    ASSERT_EQ(got.t_s[i], quantised->t_s[i]) << k;
    ASSERT_EQ(got.v_mps[i], quantised->v_mps[i]) << k;
  }
}

// Three lost First Frames: three restarts, the fourth attempt goes through. A fifth loss in a
// row would have been given up (kPlanTxMaxRetries = 3).
TEST(EcuNodePlan, LostFirstFramesAreRetriedUpToTheLimit) {
  TwoNodes t;
  t.drop_ff_1to2 = static_cast<int>(kPlanTxMaxRetries);
  std::uint32_t h = 0;
  for (; h < 3000 && !(t.n1->ready() && t.n2->ready() && t.n2->counters().plan_tx_ok == 1U); ++h) t.hold_tick(h);
  ASSERT_TRUE(t.n2->ready());
  EXPECT_EQ(t.n1->counters().plan_tx_retries, kPlanTxMaxRetries);
  EXPECT_EQ(t.n1->counters().plan_tx_ok, 1U);
  EXPECT_EQ(t.n1->counters().plan_tx_failed, 0U);
  EXPECT_EQ(t.n2->counters().plan_rx_ok, 1U);
  EXPECT_EQ(t.n2->counters().plan_rx_isotp_errors, 0U);  // node 2 never saw the lost ones
}

TEST(EcuNodePlan, LostFirstFramesBeyondTheLimitAreGivenUp) {
  TwoNodes t;
  t.drop_ff_1to2 = 1000;
  for (std::uint32_t h = 0; h < 1200; ++h) t.hold_tick(h);
  EXPECT_EQ(t.n1->counters().plan_tx_retries, kPlanTxMaxRetries);
  EXPECT_EQ(t.n1->counters().plan_tx_failed, 1U);
  EXPECT_EQ(t.n1->counters().plan_tx_ok, 0U);
  EXPECT_EQ(t.n1->counters().last_plan_tx_result, isotp::Result::timeout_bs);
  EXPECT_EQ(t.drop_ff_1to2, 1000 - 1 - static_cast<int>(kPlanTxMaxRetries));
  EXPECT_FALSE(t.n2->has_predecessor_profile());
}

TEST(EcuNodePlan, CorruptTableIsCountedAndTheNodeKeepsWaiting) {
  TwoNodes t;
  // A real 3-point table, serialised (20 + 18 + 4 = 42 bytes), one payload byte flipped after
  // the CRC was computed: the host sends it to node 2 by ISO-TP (FF + 5 CFs).
  auto p = std::make_unique<MotionProfile>();
  p->origin = ProfileOrigin::planned;
  p->point_count = 3;
  p->s0_m = t.cal2.s0_m;
  p->v_mps = {};
  p->t_s[1] = 1.0;
  p->t_s[2] = 1.5;
  p->v_mps[1] = 1.0;
  p->v_mps[2] = 2.0;
  auto tab = std::make_unique<TrajectoryTable>();
  ASSERT_EQ(tab->assign(p->s0_m, 1.0, 3, p->v_mps.data(), p->t_s.data(), p->a_mps2.data(), 1), TableError::ok);
  std::uint8_t buf[64] = {};
  std::size_t n = 0;
  ASSERT_EQ(tab->serialize(buf, sizeof(buf), &n), TableError::ok);
  ASSERT_EQ(n, 42U);
  buf[25] ^= 0x01;  // inside point 0/1 data: CRC-32 no longer matches
  isotp::Config hc;
  hc.tx_id = dbc::IsoTpPlanRx::kId;
  hc.rx_id = dbc::IsoTpPlanRxFc::kId;
  hc.padding = true;
  std::uint8_t hbuf[8] = {};
  isotp::Channel host_tx(hc, *t.ch2.host, hbuf, sizeof(hbuf));
  ASSERT_TRUE(host_tx.sender().start(buf, static_cast<std::uint32_t>(n), 0));  // FF now
  for (std::uint32_t h = 0; h < 4; ++h) {
    t.ch2.state(t.cal2.s0_m, 0, 0);
    t.ch2.sync(h, dbc::SimSyncCommand::hold);
    ASSERT_EQ(t.n2->service(), 1);
    for (const auto& f : t.ch2.drain()) (void)host_tx.on_frame(f, 10'000ULL * h);  // FC → CFs
  }
  EXPECT_EQ(host_tx.sender().result(), isotp::Result::ok);
  EXPECT_EQ(t.n2->counters().plan_rx_bad, 1U);
  EXPECT_EQ(t.n2->counters().last_table_error, TableError::crc_mismatch);
  EXPECT_EQ(t.n2->counters().plan_rx_ok, 0U);
  EXPECT_FALSE(t.n2->has_predecessor_profile());
  EXPECT_EQ(t.n2->app().plan_phase(), PlanPhase::waiting_for_predecessor);
  EXPECT_FALSE(t.n2->ready());
}

}  // namespace
}  // namespace gw::fw

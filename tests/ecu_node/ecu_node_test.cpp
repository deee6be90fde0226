// EcuNode on an inproc channel, with the test playing the host (test_host.hpp): Hold/Run
// ticks, SpeedCommand content against a directly driven EcuApp, EcuTickDone numbering, frame
// order, bad frames counted and ignored, the last vehicle's N_Bs timeout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "firmware/ecu_node/ecu_node.hpp"
#include "firmware/ecu_node/spat_input.hpp"
#include "hal/posix/posix_clock.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/ecu_node/test_host.hpp"

namespace gw::fw {
namespace {

using test::ids;
using test::TestChannel;
using test::unpack_all;

std::string scenario_path() {
  const char* src = std::getenv("GREENWAVE_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/tests/ecu_node/short_route.toml";
}

// What the node sees after pack → unpack (the quantisation of the DBC).
template <class Msg>
Msg on_the_wire(const Msg& m) {
  std::uint8_t d[8] = {};
  EXPECT_EQ(dbc::pack(m, d), dbc::Status::ok);
  Msg out;
  EXPECT_EQ(dbc::unpack(d, 8, out), dbc::Status::ok);
  return out;
}

struct Fixture {
  gw::sim::Scenario scen = gw::sim::load_scenario(scenario_path());
  hal::PosixClock clock;
};

// Runs Hold ticks until the node is ready; returns how many it took.
std::uint32_t hold_until_ready(EcuNode& node, TestChannel& ch, double s0, std::uint32_t max_ticks) {
  std::uint32_t h = 0;
  for (; h < max_ticks && !node.ready(); ++h) {
    ch.state(s0, 0.0, 0.0);
    ch.radar(false, 0.0, 0.0);
    ch.sync(h, dbc::SimSyncCommand::hold);
    EXPECT_EQ(node.service(), 1);
    const auto f = ch.drain();
    const auto done = unpack_all<dbc::EcuTickDone>(f);
    EXPECT_EQ(done.size(), 1U);
    if (!done.empty()) {
      EXPECT_EQ(done[0].tick, h);
      // It counts every frame it sent in the tick before it (plan-transfer frames included),
      // so the host's lockstep barrier does not depend on the order the bus delivers them.
      EXPECT_EQ(done[0].frames_sent, f.size() - 1);
      EXPECT_EQ(f.back().id, dbc::EcuTickDone::kId);
    }
    const auto cmd = unpack_all<dbc::SpeedCommand>(f);
    EXPECT_EQ(cmd.size(), 1U);
    if (!node.ready() && !cmd.empty()) {
      EXPECT_EQ(cmd[0].mode, dbc::Mode::standby);
      EXPECT_DOUBLE_EQ(cmd[0].target_speed, 0.0);
      EXPECT_DOUBLE_EQ(cmd[0].desired_accel, -4.0);  // light class a_min
      // Hold, not ready: SpeedCommand, EcuStatus (every Hold tick), EcuTickDone.
      EXPECT_EQ(ids(f), (std::vector<std::uint32_t>{0x200, 0x500, 0x011}));
    }
  }
  return h;
}

TEST(EcuNode, LeaderHoldThenRunMatchesEcuAppAndCountsBadFrames) {
  Fixture fx;
  const EcuCalibration cal = gw::sim::make_ecu_calibration(fx.scen, 0);
  auto node = std::make_unique<EcuNode>();
  TestChannel ch("ecu_node_test_leader");
  node->init(cal, ch.ecu_port(), ch.ecu_clock());
  EXPECT_FALSE(node->ready());

  const std::uint32_t holds = hold_until_ready(*node, ch, cal.s0_m, 2000);
  ASSERT_TRUE(node->ready());
  EXPECT_EQ(node->app().drive_mode(), DriveMode::leader);
  EXPECT_GT(holds, 1U);  // a 300-stage DP at 100 units per tick needs several ticks
  EXPECT_EQ(node->counters().hold_ticks, holds);
  EXPECT_EQ(node->counters().plan_tx_started, 1U);  // FF sent in the tick it became ready
  EXPECT_GT(node->task_stats(TaskId::dp_slice).count, 0U);
  EXPECT_EQ(node->task_stats(TaskId::control).count, 0U);  // no control task while holding
  EXPECT_EQ(node->input_to_command_latency().count(), 0U);  // nor a timed state → command

  // The reference: the same calibration, planned in one go (slicing is bit-exact).
  auto ref = std::make_unique<EcuApp>();
  ref->init(cal);
  while (ref->plan_step(nullptr, 1000) == PlanPhase::planning) {
  }
  ASSERT_EQ(ref->own_profile().point_count, node->app().own_profile().point_count);
  EXPECT_EQ(ref->own_profile().t_s[100], node->app().own_profile().t_s[100]);

  double s = cal.s0_m, v = 0.0, a = 0.0;
  for (std::uint32_t n = 0; n < 130; ++n) {
    dbc::VehicleState vs;
    vs.position = s;
    vs.speed = v;
    vs.accel = a;
    const hal::CanFrame good = ch.frame(vs);
    if (n == 5) {
      hal::CanFrame bad_crc = good;  // same counter, corrupted CRC byte, different speed
      bad_crc.data[0] ^= 0x5A;
      bad_crc.data[3] ^= 0x10;
      ch.send(bad_crc);
      hal::CanFrame short_dlc = good;
      short_dlc.len = 7;
      ch.send(short_dlc);
      hal::CanFrame unknown = good;
      unknown.id = 0x123;
      ch.send(unknown);
    }
    ch.send(good);
    ch.radar(false, 0.0, 0.0);
    ch.sync(n, dbc::SimSyncCommand::run);
    ASSERT_EQ(node->service(), 1);
    const auto f = ch.drain();

    const dbc::VehicleState seen = on_the_wire(vs);
    ControlInputs in;
    in.now_s = n * 0.01;
    in.position_m = seen.position;
    in.speed_mps = seen.speed;
    in.accel_mps2 = seen.accel;
    const ControlOutputs out = ref->control_step(in);

    const auto cmd = unpack_all<dbc::SpeedCommand>(f);
    ASSERT_EQ(cmd.size(), 1U);
    EXPECT_EQ(cmd[0].mode, dbc::Mode::dp_tracking);
    EXPECT_NEAR(cmd[0].desired_accel, out.command_mps2, 0.0005 + 1e-12) << "tick " << n;  // 0.001 LSB
    EXPECT_NEAR(cmd[0].target_speed, out.target_speed_mps, 0.005 + 1e-12);                // 0.01 LSB
    const auto done = unpack_all<dbc::EcuTickDone>(f);
    ASSERT_EQ(done.size(), 1U);
    EXPECT_EQ(done[0].tick, n);
    EXPECT_EQ(done[0].frames_sent, f.size() - 1);
    EXPECT_EQ(done[0].node_id, 1U);
    ASSERT_FALSE(f.empty());
    EXPECT_EQ(f.front().id, 0x200U);  // SpeedCommand first, EcuTickDone last
    EXPECT_EQ(f.back().id, 0x011U);
    const auto beacons = unpack_all<dbc::V2vBeaconTx>(f);
    EXPECT_EQ(beacons.size(), n % 10 == 0 ? 1U : 0U);
    if (!beacons.empty()) {
      EXPECT_EQ(beacons[0].role, dbc::Role::leader);
      EXPECT_EQ(beacons[0].plan_id, 1U);
      EXPECT_NEAR(beacons[0].input, out.command_mps2, 0.005 + 1e-12);
      EXPECT_EQ(f[1].id, 0x300U);  // beacon right after the speed command, then the status
      EXPECT_EQ(f[2].id, 0x500U);
    }
    // A crude plant: the node's command moves the vehicle, so the state changes every tick.
    a = cmd[0].desired_accel;
    v = std::max(0.0, v + a * 0.01);
    s += v * 0.01;
  }
  // Tick 5's three bad frames: one per reason, none acted on (commands matched throughout).
  EXPECT_EQ(node->decoder().drops(DropReason::bad_crc), 1U);
  EXPECT_EQ(node->decoder().drops(DropReason::wrong_dlc), 1U);
  EXPECT_EQ(node->decoder().drops(DropReason::unknown_id), 1U);
  EXPECT_EQ(node->counters().run_ticks, 130U);
  EXPECT_EQ(node->counters().tick_gaps, 0U);
  EXPECT_EQ(node->task_stats(TaskId::control).count, 130U);
  EXPECT_EQ(node->task_stats(TaskId::planning).count, holds + 13U);  // every Hold tick + ticks 0,10,…,120
  // One VehicleState → SpeedCommand latency per Run tick (the rejected copies are not timed).
  EXPECT_EQ(node->input_to_command_latency().count(), 130U);
  EXPECT_GT(node->input_to_command_latency().max(), 0U);
  // A Run tick without a new VehicleState times nothing.
  ch.radar(false, 0.0, 0.0);
  ch.sync(130, dbc::SimSyncCommand::run);
  ASSERT_EQ(node->service(), 1);
  (void)ch.drain();
  EXPECT_EQ(node->input_to_command_latency().count(), 130U);
  // Nobody answered the FF on 0x602: N_Bs (1 s = 100 ticks) ended the first attempt, and the
  // table was started again kPlanTxRetryBackoffUs (10 ticks) later; that restart's N_Bs falls
  // after tick 130, so the table is not given up yet.
  EXPECT_EQ(node->counters().last_plan_tx_result, isotp::Result::timeout_bs);
  EXPECT_EQ(node->counters().plan_tx_retries, 1U);
  EXPECT_EQ(node->counters().plan_tx_failed, 0U);
  EXPECT_EQ(node->counters().plan_tx_started, 1U);
}

TEST(EcuNode, StopEndsWithoutATick) {
  Fixture fx;
  auto node = std::make_unique<EcuNode>();
  TestChannel ch("ecu_node_test_stop");
  node->init(gw::sim::make_ecu_calibration(fx.scen, 1), ch.ecu_port(), ch.ecu_clock());
  ch.sync(0, dbc::SimSyncCommand::hold);
  EXPECT_EQ(node->service(), 1);
  (void)ch.drain();
  ch.sync(1, dbc::SimSyncCommand::stop);
  ch.sync(2, dbc::SimSyncCommand::hold);  // after Stop: never read
  EXPECT_EQ(node->service(), 0);
  EXPECT_TRUE(node->stop_requested());
  EXPECT_TRUE(ch.drain().empty());
  EXPECT_EQ(node->counters().ticks, 1U);
  EXPECT_EQ(node->service(), 0);
}

// A host clock on which every reading is 5 ms after the previous one: each measured span is
// exactly 5 ms, whatever the machine does.
class SteppingClock final : public hal::Clock {
 public:
  bool free_running() const override { return false; }
  std::uint64_t now_ns() const override { return 0; }
  bool sleep_until_ns(std::uint64_t) override { return true; }
  std::uint64_t monotonic_raw_ns() const override { return raw_ += 5'000'000; }
  std::uint64_t thread_cpu_time_ns() const override { return raw_; }

 private:
  mutable std::uint64_t raw_ = 0;
};

TEST(EcuNode, MeasuredExecTimeOnTheBusOrZeroForDeterministicTraces) {
  Fixture fx;
  SteppingClock clk;
  for (const bool on_bus : {true, false}) {
    auto node = std::make_unique<EcuNode>();
    TestChannel ch(on_bus ? "ecu_node_test_meas1" : "ecu_node_test_meas0");
    EcuNodeOptions opt;
    opt.measured_fields_on_bus = on_bus;
    ch.use_host_clock(clk);
    node->init(gw::sim::make_ecu_calibration(fx.scen, 1), ch.ecu_port(), ch.ecu_clock(), opt);
    std::vector<hal::CanFrame> f;
    for (std::uint32_t n = 0; n < 11; ++n) {  // Run ticks 0..10: the window closes at tick 10
      ch.state(-6.5, 0, 0);
      ch.sync(n, dbc::SimSyncCommand::run);
      ASSERT_EQ(node->service(), 1);
      f = ch.drain();
    }
    const auto done = unpack_all<dbc::EcuTickDone>(f);
    ASSERT_EQ(done.size(), 1U);
    // 5 ms control span > 2 ms budget: 5000 µs and Overrun on the bus, or zeros.
    EXPECT_EQ(done[0].control_exec_time, on_bus ? 5000U : 0U);
    EXPECT_EQ(done[0].overrun, on_bus ? dbc::Overrun::overrun : dbc::Overrun::in_time);
    // Ticks 0..9: 10 control + 1 planning span of 5 ms = 55 ms busy in 100 ms = 55 %.
    const auto status = unpack_all<dbc::EcuStatus>(f);
    ASSERT_EQ(status.size(), 1U);
    EXPECT_DOUBLE_EQ(status[0].task_load, on_bus ? 55.0 : 0.0);
    // The node's own statistics are the same either way.
    EXPECT_EQ(node->task_stats(TaskId::control).count, 11U);
    EXPECT_EQ(node->task_stats(TaskId::control).mean_ns(), 5'000'000U);
    EXPECT_EQ(node->task_stats(TaskId::control).overruns, 11U);
  }
}

TEST(SpatInput, OffsetFromPhaseAndTimeToChange) {
  // Light: green 40 s, red 30 s, green starts at 0 (cycle 70 s).
  SpatSample g{true, true, 30.0, 200.0, 40.0, 30.0};  // at t = 10: green, 30 s left → started at 0
  const auto tg = timing_from_spat(g, 10.0);
  EXPECT_NEAR(tg.offset_s, 0.0, 1e-9);
  SpatSample r{true, false, 20.0, 200.0, 40.0, 30.0};  // at t = 50: red, green again at 70 ≡ 0
  EXPECT_NEAR(timing_from_spat(r, 50.0).offset_s, 0.0, 1e-9);
  gw::model::SignalTiming cal{200.0, 40.0, 30.0, 0.0};
  EXPECT_TRUE(same_signal_timing(timing_from_spat(g, 10.0), cal));
  g.time_to_change_s = 30.05;  // the frame's 0.1 s rounding: still the same light
  EXPECT_TRUE(same_signal_timing(timing_from_spat(g, 10.0), cal));  // offset 69.95 ≡ −0.05
  g.time_to_change_s = 29.0;  // green started 1 s later: a different plan
  EXPECT_FALSE(same_signal_timing(timing_from_spat(g, 10.0), cal));
  g.time_to_change_s = 30.0;
  g.red_s = 35.0;
  EXPECT_FALSE(same_signal_timing(timing_from_spat(g, 10.0), cal));
}

TEST(EcuNode, SpatChangeOverCanMakesTheLeaderReplan) {
  Fixture fx;
  const EcuCalibration cal = gw::sim::make_ecu_calibration(fx.scen, 0);
  auto node = std::make_unique<EcuNode>();
  TestChannel ch("ecu_node_test_spat");
  node->init(cal, ch.ecu_port(), ch.ecu_clock());
  (void)hold_until_ready(*node, ch, cal.s0_m, 2000);
  ASSERT_TRUE(node->ready());
  auto spat = [&](double t, double red_s) {
    dbc::SpatLight0 m;
    const bool green = std::fmod(t, 40.0 + red_s) < 40.0;
    m.phase = green ? dbc::Phase::green : dbc::Phase::red;
    m.time_to_change = green ? 40.0 - std::fmod(t, 70.0) : 0.0;
    m.stop_line_position = 200;
    m.green_duration = 40.0;
    m.red_duration = red_s;
    hal::CanFrame f;
    ASSERT_EQ(ch.enc.encode_spat_light(0, m, f), dbc::Status::ok);
    ch.send(f);
  };
  for (std::uint32_t n = 0; n <= 20; ++n) {  // the calibrated timing, at 10 Hz
    ch.state(cal.s0_m, 0, 0);
    if (n % 10 == 0) spat(n * 0.01, 30.0);
    ch.sync(n, dbc::SimSyncCommand::run);
    ASSERT_EQ(node->service(), 1);
    (void)ch.drain();
  }
  EXPECT_EQ(node->counters().spat_changes, 0U);
  EXPECT_EQ(node->app().plan_phase(), PlanPhase::ready);
  // Red now 35 s: the plan's signal timing is out of date. One sample is not enough (a late
  // frame looks like a change); kSpatConfirmSamples in a row agreeing on it are.
  for (std::uint32_t i = 0; i < kSpatConfirmSamples; ++i) {
    const std::uint32_t n = 30 + 10 * i;
    for (std::uint32_t k = n - 9; k < n; ++k) {
      ch.state(cal.s0_m, 0, 0);
      ch.sync(k, dbc::SimSyncCommand::run);
      ASSERT_EQ(node->service(), 1);
      (void)ch.drain();
    }
    EXPECT_EQ(node->counters().spat_changes, 0U) << i;
    ch.state(cal.s0_m, 0, 0);
    spat(n * 0.01, 35.0);
    ch.sync(n, dbc::SimSyncCommand::run);
    ASSERT_EQ(node->service(), 1);
    if (i + 1 < kSpatConfirmSamples) (void)ch.drain();
  }
  EXPECT_EQ(node->counters().spat_changes, 1U);
  EXPECT_DOUBLE_EQ(node->app().calibration().lights[0].red_s, 35.0);
  EXPECT_EQ(node->app().plan_phase(), PlanPhase::planning);  // the leader re-plans from here
}

TEST(EcuNode, RamReport) {
  // The ECU image's static RAM: EcuApp (DP workspace) + buffers; reported, and under budget.
  std::printf("sizeof(EcuNode) = %zu B (EcuApp %zu B, Scheduler %zu B), budget %zu B\n", sizeof(EcuNode),
              sizeof(EcuApp), sizeof(Scheduler), kEcuNodeRamBudget);
  EXPECT_LE(sizeof(EcuNode), kEcuNodeRamBudget);
  EXPECT_GE(sizeof(EcuNode), sizeof(EcuApp) + 2 * kMaxSerializedTableBytes);
}

}  // namespace
}  // namespace gw::fw

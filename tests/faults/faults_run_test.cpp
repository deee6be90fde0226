// Faulted bus runs end to end (greenwave run --faults, in-process ECUs, the short scenario):
// detection of every corrupted frame, replay from the seed, and the platoon staying safe
// through a radar outage, SPaT and bus faults and ECU restarts.
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/faults/faulted_run.hpp"

namespace {

using namespace gw::test;

TEST(FaultsRun, EveryCorruptedFrameIsRejectedInBothDirectionsAndThePlatoonIsSafe) {
  const Faulted r = run("corrupt", "can.flip=0.005,can.crc=0.005,can.counter=0.005", 3);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto& inj = r.report["faults"]["injected"];
  const auto down = inj["host_to_ecu"]["corrupted"].get<std::uint64_t>();
  const auto up = inj["ecu_to_host"]["corrupted"].get<std::uint64_t>();
  EXPECT_GT(down, 100U);
  EXPECT_GT(up, 50U);
  const auto& ecus = r.report["e2e_rejected"]["by_ecus"];
  const auto& host = r.report["e2e_rejected"]["by_host"];
  EXPECT_GE(ecus["bad_crc"].get<std::uint64_t>() + ecus["bad_sequence"].get<std::uint64_t>(), down);
  EXPECT_GE(host["bad_crc"].get<std::uint64_t>() + host["bad_sequence"].get<std::uint64_t>(), up);
  EXPECT_GE(ecus["bad_sequence"].get<std::uint64_t>(), inj["host_to_ecu"]["bad_counter"].get<std::uint64_t>());
  EXPECT_EQ(total(r.summary, "collisions"), 0);
  EXPECT_EQ(total(r.summary, "red_crossings"), 0);
  EXPECT_NE(r.out.find("replay: greenwave run"), std::string::npos);
  cleanup(r);
}

TEST(FaultsRun, TheSeedAndTheSpecReplayTheRunExactly) {
  const std::string f = "can.drop=0.01,can.dup=0.01,can.delay=0.01,v2v.loss=0.3,v2v.ge=0.05:0.2:1,radar.noise_m=0.2";
  const Faulted a = run("replay_a", f, 42), b = run("replay_b", f, 42), c = run("replay_c", f, 43);
  ASSERT_EQ(a.code, 0) << a.out;
  ASSERT_EQ(b.code, 0) << b.out;
  ASSERT_EQ(c.code, 0) << c.out;
  EXPECT_EQ(a.summary["vehicles"], b.summary["vehicles"]);
  EXPECT_EQ(a.report["faults"]["injected"], b.report["faults"]["injected"]);
  EXPECT_NE(a.report["faults"]["injected"], c.report["faults"]["injected"]);
  cleanup(a);
  cleanup(b);
  cleanup(c);
}

// Radar outage on every follower: a follower must not read "no target" as free road (it
// would run into the vehicle ahead), and a new leader must slow down with the others.
TEST(FaultsRun, RadarOutageSlowsTheFollowersDownInsteadOfCrashing) {
  const Faulted r = run("radar", "radar.outage=40:45,radar.dropout=0.3");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(r.report["faults"]["injected"]["radar_dropouts"].get<int>(), 1000);
  EXPECT_EQ(total(r.summary, "collisions"), 0);
  EXPECT_EQ(total(r.summary, "red_crossings"), 0);
  for (const auto& v : r.summary["vehicles"])
    if (v["min_gap_m"].is_number()) {
      EXPECT_GE(v["min_gap_m"].get<double>(), 1.9) << v["index"];
    }
  cleanup(r);
}

// Power cycle of the initial leader, a follower and the heavy new leader mid-run: each comes
// back under control at once (ACC/CACC or its re-planned DP), nobody collides or runs a red.
TEST(FaultsRun, RestartedEcusComeBackSafeMidRun) {
  for (const char* f : {"ecu.restart=1@30", "ecu.restart=3@40", "ecu.restart=4@50"}) {
    const Faulted r = run(fmt::format("restart{}", f[12]), f);
    ASSERT_EQ(r.code, 0) << f << "\n" << r.out;
    ASSERT_EQ(r.report["restarts"].size(), 1U) << f;
    const auto& x = r.report["restarts"][0];
    EXPECT_GE(x["controlled_t_s"].get<double>(), x["t_s"].get<double>()) << f;
    EXPECT_LE(x["controlled_t_s"].get<double>(), x["t_s"].get<double>() + 0.2) << f;
    const int node = x["node"].get<int>();
    EXPECT_EQ(r.report["ecus"][node - 1]["timing"]["counters"]["restarts_without_plan"].get<int>(), 1) << f;
    if (node == 1) {
      EXPECT_GE(x["plan_t_s"].get<double>(), x["t_s"].get<double>()) << "the leader re-plans";
    }
    EXPECT_EQ(total(r.summary, "collisions"), 0) << f;
    EXPECT_EQ(total(r.summary, "red_crossings"), 0) << f;
    for (const auto& v : r.summary["vehicles"]) EXPECT_TRUE(v["finished"].get<bool>()) << f << " " << v["index"];
    cleanup(r);
  }
}

// The initial leader power-cycled after it reached the route end (≈ 100 s on the short
// route): nothing is left to plan, so it comes up stopping (Acc, under control), not in
// SafeStop for a plan it cannot make.
TEST(FaultsRun, InitialLeaderRestartedPastTheRouteEndComesUpUnderControl) {
  const Faulted r = run("restart_end", "ecu.restart=1@150");
  ASSERT_EQ(r.code, 0) << r.out;
  ASSERT_EQ(r.report["restarts"].size(), 1U);
  const auto& x = r.report["restarts"][0];
  EXPECT_GE(x["controlled_t_s"].get<double>(), x["t_s"].get<double>());
  EXPECT_LE(x["controlled_t_s"].get<double>(), x["t_s"].get<double>() + 0.2);
  EXPECT_LT(x["plan_t_s"].get<double>(), 0.0) << "no plan past the route end";
  EXPECT_LT(r.summary["vehicles"][0]["travel_time_s"].get<double>(), 150.0) << "the leader had finished";
  for (const auto& m : r.report["ecus"][0]["modes"]) EXPECT_NE(m["mode"].get<std::string>(), "SafeStop");
  EXPECT_EQ(total(r.summary, "collisions"), 0);
  cleanup(r);
}

TEST(FaultsRun, SpatLossAndOutageAndBusFaultsKeepThePlatoonSafe) {
  const Faulted r = run("spat", "spat.loss=0.5,spat.outage=20:60,can.babble=30:40,can.silence=50:51", 5);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(r.report["faults"]["injected"]["spat_lost"].get<int>(), 1000);
  EXPECT_GT(r.report["faults"]["injected"]["babble_frames"].get<int>(), 1000);
  EXPECT_GT(r.report["faults"]["injected"]["silenced"].get<int>(), 100);
  EXPECT_EQ(total(r.summary, "collisions"), 0);
  EXPECT_EQ(total(r.summary, "red_crossings"), 0);
  cleanup(r);
}

TEST(FaultsRun, OptionsThatDoNotApplyAreRefused) {
  expect_refused("bad_key", "can.flop=1", "unknown key 'can.flop'");
  expect_refused("stall_lockstep", "ecu.stall=2@10", "ecu.stall needs ECU processes this run starts", "ubus");
  expect_refused("restart_socketcan", "ecu.restart=2@10", "ecu.restart needs --bus inproc", "socketcan:vcan");
  expect_refused("change_light", "spat.change_t=5,spat.change_light=2,spat.change_shift_s=10",
                 "spat.change_light: light 2 is not on the route (1..1");
  expect_refused("change_noop", "spat.change_t=5,spat.change_shift_s=70", "the new program is the old one");
  expect_refused("direct", "can.drop=0.1", "does not apply to --bus direct", "direct");
  expect_refused("channel", "radar.channel=9", "radar.channel: node 9 is outside the platoon (1..5)");
}

// Lost plan-transfer frames before release: the first First Frame and the first flow control
// the host sees are dropped, both of vehicle 1's hop (its table is the first sent). Its first
// attempt loses the FF, its second the FC that vehicle 2 sent; each time N_Bs (1 s) runs out
// and vehicle 1 sends its table again 100 ms later (plan_transfer.hpp). The third attempt
// goes through, and the run is the fault-free one after a longer planning phase.
TEST(FaultsRun, LostPlanFramesAreRetriedAndTheRunIsTheFaultFreeOne) {
  const Faulted clean = run("plan_clean", "");
  const Faulted r = run("plan_lost", "plan.drop_fc=1,plan.drop_ff=1");
  ASSERT_EQ(clean.code, 0) << clean.out;
  ASSERT_EQ(r.code, 0) << r.out;
  const auto& inj = r.report["faults"]["injected"];
  EXPECT_EQ(inj["plan_fc_dropped"].get<int>(), 1);
  EXPECT_EQ(inj["plan_ff_dropped"].get<int>(), 1);
  int retries = 0, failed = 0, isotp_errors = 0;
  for (const auto& e : r.report["ecus"]) {
    const auto& c = e["timing"]["counters"];
    retries += c["plan_tx_retries"].get<int>();
    failed += c["plan_tx_failed"].get<int>();
    isotp_errors += c["plan_rx_isotp_errors"].get<int>();
  }
  EXPECT_EQ(r.report["ecus"][0]["timing"]["counters"]["plan_tx_retries"].get<int>(), 2);
  EXPECT_EQ(retries, 2);
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(isotp_errors, 1);  // vehicle 2's reception whose FC was lost: ended by N_Cr
  // Two lost attempts: 2 × (N_Bs 100 ticks + back-off 10 ticks) more Hold ticks.
  EXPECT_GE(r.report["hold_ticks"].get<long>(), clean.report["hold_ticks"].get<long>() + 200);
  EXPECT_EQ(r.summary["vehicles"], clean.summary["vehicles"]);
  cleanup(clean);
  cleanup(r);
}

}  // namespace

// Fixed workloads for instruction counts under valgrind's callgrind (tools/callgrind_tasks.py).
// Each phase is set up unmeasured, then every measured release is bracketed by
// CALLGRIND_ZERO_STATS / CALLGRIND_DUMP_STATS_AT, so that, with --collect-atstart=no and
// --toggle-collect on the task's function, each dump holds that task's instructions in one
// release. Outside valgrind the requests are no-ops and the program just runs.
//   gw_instr_workload leader|cacc|acc|planning|dp_slice|dp_solve [releases]
//   leader:   the leader's control task tracking its DP reference (Run ticks)
//   cacc:     the follower's control task with a fresh beacon every 100 ms (CACC)
//   acc:      the follower's control task after the beacon timeout (ACC fallback)
//   planning: the leader's planning task (EcuStatus, SPaT check) every 10th Run tick
//   dp_slice: the leader's DP slices of each Hold release while it plans
//   dp_solve: one full DP solve of the leader (EcuApp::plan_step until ready), one dump;
//             a third argument names the scenario (default the short test route)
#include <valgrind/callgrind.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "firmware/ecu_node/ecu_node.hpp"
#include "hal/posix/posix_clock.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "tests/ecu_node/test_host.hpp"

using namespace gw;

namespace {

hal::CanFrame with_id(hal::CanFrame f, std::uint32_t id) {
  f.id = id;
  return f;
}

struct Platoon {
  sim::Scenario scen;
  hal::PosixClock clock;
  fw::test::TestChannel ch1{"instr_1"};
  fw::test::TestChannel ch2{"instr_2"};
  std::unique_ptr<fw::EcuNode> n1 = std::make_unique<fw::EcuNode>();
  std::unique_ptr<fw::EcuNode> n2 = std::make_unique<fw::EcuNode>();
  fw::EcuCalibration cal1, cal2;
  std::vector<hal::CanFrame> to1, to2;

  explicit Platoon(const std::string& path) : scen(sim::load_scenario(path)) {
    cal1 = sim::make_ecu_calibration(scen, 0);
    cal2 = sim::make_ecu_calibration(scen, 1);
    n1->init(cal1, ch1.ecu_port(), ch1.ecu_clock());
    n2->init(cal2, ch2.ecu_port(), ch2.ecu_clock());
  }

  void relay() {
    for (const auto& f : ch1.drain())
      if (f.id == dbc::IsoTpPlanTx::kId) to2.push_back(with_id(f, dbc::IsoTpPlanRx::kId));
    for (const auto& f : ch2.drain()) {
      if (f.id == dbc::IsoTpPlanRxFc::kId) to1.push_back(with_id(f, dbc::IsoTpPlanTxFc::kId));
      if (f.id == dbc::IsoTpPlanTx::kId && (f.data[0] & 0xF0U) == 0x10U) {
        hal::CanFrame fc;
        fc.id = dbc::IsoTpPlanTxFc::kId;
        fc.len = 8;
        const std::uint8_t b[8] = {0x30, 0x00, 0x00, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC};
        std::memcpy(fc.data, b, 8);
        to2.push_back(fc);
      }
    }
  }

  void prepare(dbc::SimSyncCommand cmd, std::uint32_t n, bool beacon) {
    const double gap = cal1.s0_m - cal2.s0_m - cal2.predecessor_length_m;
    const double t = n * 0.01;
    const double v = cmd == dbc::SimSyncCommand::run ? 5.0 : 0.0;
    ch1.state(cal1.s0_m + v * t, v, 0);
    ch1.radar(false, 0, 0);
    ch2.state(cal2.s0_m + v * t, v, 0);
    ch2.radar(true, gap, 0);
    if (beacon) ch2.beacon(0.0, 0.0, v, cal1.s0_m + v * t);
    for (const auto& f : to1) ch1.send(f);
    for (const auto& f : to2) ch2.send(f);
    to1.clear();
    to2.clear();
    ch1.sync(n, cmd);
    ch2.sync(n, cmd);
  }

  bool plan() {
    for (std::uint32_t h = 0; h < 5000; ++h) {
      if (n1->ready() && n2->ready() && n2->counters().plan_tx_ok == 1U) return true;
      prepare(dbc::SimSyncCommand::hold, h, false);
      (void)n1->service();
      (void)n2->service();
      relay();
    }
    return false;
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: gw_instr_workload leader|cacc|acc|planning|dp_slice|dp_solve [releases]\n");
    return 2;
  }
  const std::string phase = argv[1];
  const int releases = argc > 2 ? std::atoi(argv[2]) : 200;
  const char* src = std::getenv("GREENWAVE_SOURCE_DIR");
  const std::string path = std::string(src != nullptr ? src : ".") + "/tests/ecu_node/short_route.toml";
  if (phase == "dp_solve") {
    sim::Scenario scen = sim::load_scenario(argc > 3 ? std::string(argv[3]) : path);
    auto app = std::make_unique<fw::EcuApp>();
    app->init(sim::make_ecu_calibration(scen, 0));
    CALLGRIND_ZERO_STATS;
    while (app->plan_step(nullptr, 1000) == fw::PlanPhase::planning) {
    }
    CALLGRIND_DUMP_STATS_AT("dp_solve");
    std::printf("dp_solve: %d points\n", app->own_profile().point_count);
    return app->plan_phase() == fw::PlanPhase::ready ? 0 : 1;
  }
  if (phase == "dp_slice") {
    Platoon p(path);
    int measured = 0;
    for (std::uint32_t h = 0; measured < releases && !p.n1->ready(); ++h) {
      p.prepare(dbc::SimSyncCommand::hold, h, false);
      CALLGRIND_ZERO_STATS;
      (void)p.n1->service();
      CALLGRIND_DUMP_STATS_AT("dp_slice");
      ++measured;
      (void)p.n2->service();
      p.relay();
    }
    std::printf("dp_slice: %d releases measured\n", measured);
    return 0;
  }
  if (phase != "leader" && phase != "cacc" && phase != "acc" && phase != "planning") {
    std::fprintf(stderr, "gw_instr_workload: unknown phase '%s'\n", phase.c_str());
    return 2;
  }
  Platoon p(path);
  if (!p.plan()) {
    std::fprintf(stderr, "gw_instr_workload: planning did not finish\n");
    return 1;
  }
  const bool follower = phase == "cacc" || phase == "acc";
  fw::EcuNode& node = follower ? *p.n2 : *p.n1;
  // acc: beacons stop after tick 0; the fallback is reached after the beacon timeout (1 s),
  // so the measured releases start at tick 150.
  const std::uint32_t warmup = phase == "acc" ? 150U : 20U;
  int measured = 0;
  for (std::uint32_t n = 0; measured < releases; ++n) {
    const bool beacon = phase == "acc" ? n == 0 : n % 10 == 0;
    p.prepare(dbc::SimSyncCommand::run, n, beacon);
    fw::EcuNode& other = follower ? *p.n1 : *p.n2;
    (void)other.service();
    const bool measure = n >= warmup && (phase != "planning" || n % 10 == 0);
    if (measure) CALLGRIND_ZERO_STATS;
    (void)node.service();
    if (measure) {
      CALLGRIND_DUMP_STATS_AT(phase.c_str());
      ++measured;
    }
    p.relay();
  }
  const auto mode = node.last_outputs().cacc_mode;
  std::printf("%s: %d releases measured, last CACC mode %d, drive mode %d\n", phase.c_str(), measured,
              static_cast<int>(mode), static_cast<int>(node.app().drive_mode()));
  if (phase == "cacc" && mode != fw::CaccMode::cacc) return 1;
  if (phase == "acc" && mode != fw::CaccMode::acc) return 1;
  return 0;
}

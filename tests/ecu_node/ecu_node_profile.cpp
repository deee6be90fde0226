// Per-task execution times of EcuNode on a real scenario (default paper-II, vehicles 1..N):
// N nodes on inproc channels, this program as the host (Hold until every node is ready, with
// the ISO-TP relay k → k+1, then Run ticks with a first-order-lag point-mass plant, beacons
// relayed without delay). Prints the task table's stats per node. Figures, not a test.
//   gw_ecu_node_profile [scenario] [vehicles] [run_ticks]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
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

struct Vehicle {
  std::unique_ptr<fw::test::TestChannel> ch;
  std::unique_ptr<fw::EcuNode> node;
  fw::EcuCalibration cal;
  double s = 0, v = 0, a = 0, u = 0;
  std::vector<hal::CanFrame> due;  // relayed frames for the next tick
};

hal::CanFrame with_id(hal::CanFrame f, std::uint32_t id) {
  f.id = id;
  return f;
}

void print_stats(const char* label, const fw::TaskStats& t) {
  std::printf("  %-9s n=%-7u min %8.1f  mean %8.1f  max %9.1f us  overruns %u  misses %u\n", label, t.count,
              t.count ? t.min_ns / 1e3 : 0.0, t.mean_ns() / 1e3, t.max_ns / 1e3, t.overruns, t.deadline_misses);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string scen_name = argc > 1 ? argv[1] : "paper-II";
  const sim::Scenario scen = sim::load_scenario(scen_name);
  const int n = std::min(argc > 2 ? std::atoi(argv[2]) : 3, static_cast<int>(scen.platoon.size()));
  const int run_ticks = argc > 3 ? std::atoi(argv[3]) : 3000;
  hal::PosixClock clock;
  std::vector<Vehicle> veh(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& x = veh[static_cast<std::size_t>(i)];
    x.ch = std::make_unique<fw::test::TestChannel>("profile_" + std::to_string(i + 1));
    x.node = std::make_unique<fw::EcuNode>();
    x.cal = sim::make_ecu_calibration(scen, i);
    x.node->init(x.cal, x.ch->ecu_port(), x.ch->ecu_clock());
    x.s = x.cal.s0_m;
  }
  auto tick = [&](std::uint32_t t, dbc::SimSyncCommand cmd) {
    for (int i = 0; i < n; ++i) {
      auto& x = veh[static_cast<std::size_t>(i)];
      x.ch->state(x.s, x.v, x.a);
      if (i == 0) {
        x.ch->radar(false, 0, 0);
      } else {
        const auto& p = veh[static_cast<std::size_t>(i - 1)];
        x.ch->radar(true, std::min(250.0, p.s - x.s - x.cal.predecessor_length_m), p.v - x.v);
      }
      for (const auto& f : x.due) x.ch->send(f);
      x.due.clear();
      x.ch->sync(t, cmd);
    }
    for (auto& x : veh) (void)x.node->service();
    for (int i = 0; i < n; ++i) {
      auto& x = veh[static_cast<std::size_t>(i)];
      for (const auto& f : x.ch->drain()) {
        const bool has_next = i + 1 < n;
        if (f.id == dbc::SpeedCommand::kId) {
          dbc::SpeedCommand m;
          (void)dbc::unpack(f.data, f.len, m);
          x.u = m.desired_accel;
        } else if (f.id == dbc::V2vBeaconTx::kId && has_next) {
          veh[static_cast<std::size_t>(i + 1)].due.push_back(fw::relay_v2v_beacon(f));
        } else if (f.id == dbc::IsoTpPlanTx::kId && has_next) {
          veh[static_cast<std::size_t>(i + 1)].due.push_back(with_id(f, dbc::IsoTpPlanRx::kId));
        } else if (f.id == dbc::IsoTpPlanRxFc::kId && i > 0) {
          veh[static_cast<std::size_t>(i - 1)].due.push_back(with_id(f, dbc::IsoTpPlanTxFc::kId));
        }
      }
    }
  };
  std::uint32_t h = 0;
  auto all_ready = [&] { return std::all_of(veh.begin(), veh.end(), [](const Vehicle& x) { return x.node->ready(); }); };
  for (; h < 100000 && !all_ready(); ++h) tick(h, dbc::SimSyncCommand::hold);
  std::printf("%s, vehicles 1..%d: planning phase %u Hold ticks\n", scen.name.c_str(), n, h);
  const double dt = scen.rates.control_period_s;
  for (int t = 0; t < run_ticks; ++t) {
    tick(static_cast<std::uint32_t>(t), dbc::SimSyncCommand::run);
    for (auto& x : veh) {  // first-order driveline lag τ = 0.1 s, Euler at the control period
      x.a += (x.u - x.a) * dt / 0.1;
      x.v = std::max(0.0, x.v + x.a * dt);
      x.s += x.v * dt;
    }
  }
  for (int i = 0; i < n; ++i) {
    const auto& x = *veh[static_cast<std::size_t>(i)].node;
    std::printf("node %d (%s, %s): plan rx %u tx %u, hold %u run %u, E2E errors %u, drops %u\n", i + 1,
                x.app().drive_mode() == fw::DriveMode::leader ? "leader" : "follower",
                scen.classes[static_cast<std::size_t>(scen.platoon[static_cast<std::size_t>(i)])].name.c_str(),
                x.counters().plan_rx_ok, x.counters().plan_tx_ok, x.counters().hold_ticks, x.counters().run_ticks,
                x.decoder().e2e_error_total(), x.decoder().total_drops());
    print_stats("control", x.task_stats(fw::TaskId::control));
    print_stats("planning", x.task_stats(fw::TaskId::planning));
    print_stats("dp_slice", x.task_stats(fw::TaskId::dp_slice));
  }
  return 0;
}

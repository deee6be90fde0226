// greenwave-ecu: one vehicle's ECU as a process — the firmware (EcuNode, static) on a HAL bus
// backend and clock. See docs/bus_protocol.md and sim_host/ecu_main/ecu_args.hpp.
// Exit codes: 0 stopped by the host (SimSync Stop) or --help; 2 bad arguments / scenario /
// bus; 3 the host went silent (--host-timeout); 128 + signal after SIGINT/SIGTERM (the tick
// is finished and the trace flushed first).
#include <atomic>
#include <cstdint>
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/ecu_node/ecu_node.hpp"
#include "hal/factory/can_port_factory.hpp"
#include "sim_host/clock_mode/clock_mode.hpp"
#include "sim_host/ecu_main/ecu_args.hpp"
#include "sim_host/ecu_main/ecu_loop.hpp"
#include "sim_host/ecu_main/ecu_stats_json.hpp"
#include "sim_host/runner/platoon_run.hpp"
#include "sim_host/ecu_main/task_stacks.hpp"
#include "sim_host/ecu_main/traced_port.hpp"
#include "sim_host/heap_guard/heap_guard.hpp"
#include "sim_host/host_sim/rt_priority.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "sim_host/trace/candump_writer.hpp"

namespace {

// The ECU image's one node: static, as on the target (≈ 945 KB, over half of it the DP workspace).
gw::fw::EcuNode g_node;
// Each task's own stack, static; painted at start, its high-water mark read at the end.
alignas(64) std::uint8_t g_task_stacks[gw::fw::kTaskCount][gw::sim::kPhysicalStackBytes];

std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int fail(const std::string& msg) {
  std::fprintf(stderr, "greenwave-ecu: %s\n", msg.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const gw::sim::ArgsResult parsed = gw::sim::parse_ecu_args(std::vector<std::string>(argv, argv + argc));
  if (!parsed.args) {
    std::fprintf(parsed.exit_code == 0 ? stdout : stderr, "%s\n", parsed.message.c_str());
    return parsed.exit_code;
  }
  const gw::sim::EcuArgs& a = *parsed.args;
  gw::sim::Scenario scen;
  try {
    scen = gw::sim::load_scenario(a.scenario);
  } catch (const std::exception& e) {
    return fail(fmt::format("scenario '{}': {}", a.scenario, e.what()));
  }
  const int n = static_cast<int>(scen.platoon.size());
  if (a.node < 1 || a.node > n)
    return fail(fmt::format("--node {}: scenario '{}' has vehicles 1..{}", a.node, scen.name, n));
  std::string err;
  std::unique_ptr<gw::hal::CanPort> backend = gw::hal::open_can_port(a.bus, err);
  if (!backend) return fail(fmt::format("--bus {}: {}", a.bus, err));
  std::unique_ptr<gw::sim::trace::CandumpWriter> writer;
  if (!a.trace_path.empty()) {
    // The log's interface column: the channel, without the scheme or a ?wake= option.
    const auto colon = a.bus.find(':');
    const std::string channel = colon == std::string::npos ? a.bus : a.bus.substr(colon + 1);
    writer = std::make_unique<gw::sim::trace::CandumpWriter>(a.trace_path, channel.substr(0, channel.find('?')));
    if (!writer->ok()) return fail(fmt::format("--trace {}: {}", a.trace_path, writer->error()));
  }
  // Lockstep: the ECU sleeps until its SimSync (the tick release); the host's earlier frames
  // of the tick are queued, not one wake-up each. Real time releases on the clock instead.
  if (a.clock == gw::sim::ClockMode::lockstep)
    backend->set_wakeup_filter(gw::hal::CanFilter{gw::dbc::SimSync::kId, gw::hal::kCanSffMask | gw::hal::kCanEffFlag |
                                                                            gw::hal::kCanRtrFlag});
  gw::sim::TracedPort port(std::move(backend), writer.get());

  gw::fw::EcuNodeOptions opt = gw::sim::make_ecu_node_options(scen, a.node - 1, a.deterministic);
  gw::sim::FcontextTaskStacks stacks(g_task_stacks);
  opt.stacks = &stacks;
  gw::sim::EcuClock clock(a.clock, port);
  g_node.init(gw::sim::make_ecu_calibration(scen, a.node - 1), clock.port(), clock.clock(), opt);

  const bool rt = a.clock == gw::sim::ClockMode::realtime;
  const std::string policy = rt ? gw::sim::apply_rt_priority(a.rt_priority) + ", " + gw::sim::lock_current_memory()
                                : std::string("SCHED_OTHER");
  std::printf("greenwave-ecu node %d/%d of '%s' on %s, %s clock, %s\n%s\n", a.node, n, scen.name.c_str(),
              a.bus.c_str(), rt ? "realtime" : "lockstep", policy.c_str(), gw::sim::ram_report().c_str());
  std::fflush(stdout);
  install_signal_handlers();

  // Init is over: from here to the end of the loop every allocation is counted (the firmware
  // allows none; the HAL backends and the trace writer must not need any either).
  gw::sim::heap_guard::arm();
  gw::sim::LoopResult r = gw::sim::run_ecu(g_node, clock.clock(), a.host_timeout_s, g_stop);
  r.skipped_releases = clock.skipped_releases();
  gw::sim::heap_guard::disarm();
  if (writer) (void)writer->close();
  std::printf("%s\n", gw::sim::stats_summary(g_node, r).c_str());
  std::printf("stack high-water marks: control %zu B, planning %zu B, dp_slice %zu B (budgets %u/%u/%u B)\n",
              stacks.high_water(static_cast<std::size_t>(gw::fw::TaskId::control)),
              stacks.high_water(static_cast<std::size_t>(gw::fw::TaskId::planning)),
              stacks.high_water(static_cast<std::size_t>(gw::fw::TaskId::dp_slice)), gw::fw::kControlTask.stack_bytes,
              gw::fw::kPlanningTask.stack_bytes, gw::fw::kDpSliceTask.stack_bytes);
  std::printf("heap: %llu allocations after init (%llu B)\n",
              static_cast<unsigned long long>(gw::sim::heap_guard::allocations()),
              static_cast<unsigned long long>(gw::sim::heap_guard::bytes()));
  // The role decision with the numbers behind it (paper §3.3), as the in-process run logs it.
  const std::string decision = g_node.ready() ? gw::sim::describe_decision(scen, a.node - 1, g_node.app()) : "";
  if (!decision.empty()) std::printf("%s\n", decision.c_str());
  if (!a.stats_json_path.empty()) {
    auto j = gw::sim::ecu_stats_json(g_node, r.skipped_releases);
    j["decision"] = decision;
    for (std::size_t k = 0; k < gw::fw::kTaskCount; ++k) {
      auto& t = j["tasks"][gw::fw::kTaskTable[k].name];
      t["stack_hwm_bytes"] = stacks.high_water(k);
      t["stack_budget_bytes"] = gw::fw::kTaskTable[k].stack_bytes;
      t["stack_runs"] = stacks.runs(k);
    }
    j["heap"] = {{"allocs_after_init", gw::sim::heap_guard::allocations()},
                 {"bytes_after_init", gw::sim::heap_guard::bytes()},
                 {"first_after_init", gw::sim::heap_guard::first_allocation()}};
    std::ofstream js(a.stats_json_path);
    js << j.dump(2) << "\n";
    if (!js) std::fprintf(stderr, "greenwave-ecu node %d: cannot write --stats-json %s\n", a.node, a.stats_json_path.c_str());
  }
  switch (r.exit) {
    case gw::sim::EcuExit::stopped:
      return 0;
    case gw::sim::EcuExit::host_gone:
      std::fprintf(stderr, "greenwave-ecu node %d: host silent for %.1f s, exiting\n", a.node, a.host_timeout_s);
      return 3;
    case gw::sim::EcuExit::signalled:
      break;
  }
  return 128 + static_cast<int>(g_signal);
}

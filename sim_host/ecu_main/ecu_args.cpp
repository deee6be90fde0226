#include "sim_host/ecu_main/ecu_args.hpp"

#include <CLI/CLI.hpp>

namespace gw::sim {

ArgsResult parse_ecu_args(const std::vector<std::string>& argv) {
  CLI::App app{"greenwave-ecu: one vehicle's ECU (firmware + HAL) on its CAN channel", "greenwave-ecu"};
  EcuArgs a;
  std::string clock = "lockstep";
  app.add_option("--scenario", a.scenario, "scenario name (bundled) or .toml file")->required();
  app.add_option("--node", a.node, "1-based index of this vehicle in the platoon")->required()->check(
      CLI::PositiveNumber);
  app.add_option("--bus", a.bus, "bus URI: ubus:gw01[?wake=<group>] | inproc:gw01[?wake=<group>] | socketcan:vcan1")
      ->required();
  app.add_option("--clock", clock, "lockstep (host SimSync releases ticks) or realtime (CLOCK_MONOTONIC)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--trace", a.trace_path, "candump log of every frame sent and received");
  app.add_option("--stats-json", a.stats_json_path, "write the task statistics and counters as JSON at exit");
  app.add_option("--host-timeout", a.host_timeout_s, "exit when the host is silent this long [s]")
      ->check(CLI::PositiveNumber);
  app.add_flag("--deterministic", a.deterministic,
               "send 0 for the host-clock measurements on the bus (EcuTickDone exec time, EcuStatus load), "
               "so that two lockstep runs give byte-identical traces");
  app.add_option("--rt-priority", a.rt_priority,
                 "realtime clock: SCHED_FIFO priority of this process, best effort (0 = SCHED_OTHER)")
      ->check(CLI::Range(0, 99));
  std::vector<std::string> rev(argv.rbegin(), argv.rend() - 1);  // CLI11 wants them reversed, no argv[0]
  ArgsResult r;
  try {
    app.parse(rev);
  } catch (const CLI::CallForHelp&) {
    r.exit_code = 0;
    r.message = app.help();
    return r;
  } catch (const CLI::ParseError& e) {
    r.exit_code = 2;
    r.message = std::string("greenwave-ecu: ") + e.what() + "\nRun with --help for usage.";
    return r;
  }
  a.clock = parse_clock_mode(clock).value_or(ClockMode::lockstep);  // CLI11 checked the set
  r.args = a;
  return r;
}

}  // namespace gw::sim

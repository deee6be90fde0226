// Command line of greenwave-ecu (one ECU process = firmware + HAL backends):
//   greenwave-ecu --scenario <name|file> --node <1-based index> --bus <uri>
//                 --clock lockstep|realtime [--trace file.log] [--host-timeout seconds]
//                 [--deterministic] [--rt-priority N] [--stats-json file.json]
// Bad arguments and bad scenarios are reported as one clear message; the caller exits 2.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim_host/clock_mode/clock_mode.hpp"

namespace gw::sim {

struct EcuArgs {
  std::string scenario;
  int node = 0;                    // 1-based platoon index
  std::string bus;                 // ubus:gw01 | inproc:gw01 | socketcan:vcan1, ring buses [?wake=<group>]
  ClockMode clock = ClockMode::lockstep;
  std::string trace_path;          // empty: no trace
  std::string stats_json_path;     // empty: no JSON statistics file at exit
  double host_timeout_s = 10.0;    // exit when nothing arrived from the host for this long
  bool deterministic = false;      // send 0 for host-clock measurements on the bus
  int rt_priority = 10;            // realtime clock: SCHED_FIFO priority (0 = stay SCHED_OTHER)
};

struct ArgsResult {
  std::optional<EcuArgs> args;  // empty: exit with `exit_code` after printing `message`
  int exit_code = 0;            // 0 for --help, 2 for bad arguments
  std::string message;
};

ArgsResult parse_ecu_args(const std::vector<std::string>& argv);

}  // namespace gw::sim

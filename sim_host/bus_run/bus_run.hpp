// `greenwave run --bus …`: the platoon as ECUs on CAN channels with the host simulator as
// lockstep master (docs/bus_protocol.md). Transports:
//   ubus[:NAME]       (default) one greenwave-ecu process per vehicle on ubus:NAMENN (default
//                     NAME: gw<pid>- spawned, gw attached), spawned
//                     here (or, with attach, started by someone else: the HIL case);
//   inproc            the same HostSimulator with the EcuNodes in this process on inproc:gwNN,
//                     serviced after each tick's frames — exactly the code of the process run;
//   socketcan:<pfx>   interfaces <pfx>1..<pfx>N (needs a kernel with AF_CAN).
// Whatever the transport, the outcome is the same RunResult plus one candump log per channel
// (<out>/can/gwNN.log) and <out>/bus_report.json.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim_host/bus_run/run_phase_meter.hpp"
#include "sim_host/host_sim/host_config.hpp"
#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

struct BusRunOptions {
  std::string bus = "ubus";
  bool attach = false;
  std::string ecu_binary;     // "" = the greenwave-ecu next to this executable
  std::string scenario_arg;   // passed to every greenwave-ecu as --scenario (name or .toml)
  std::string out_dir;        // results folder: can/, ecu/ and bus_report.json go here
  HostConfig host;            // clock mode, V2V link, timeouts, faults (trace_dir is set here)
  double attach_timeout_s = 60.0;
  bool progress = false;      // live progress line on stderr (the caller checks isatty)
  bool ecu_traces = false;    // also let every ECU write its own candump log (--trace)
  bool deterministic = false; // ECUs send 0 for host-clock measurements (greenwave-ecu --deterministic)
  bool traces = true;         // the host's candump log per channel (<out>/can/gwNN.log)
  HeapProbe* heap_probe = nullptr;  // counts the host's run-phase allocations (null = not counted)
  // --ecu-target qemu:K (docs/target.md): vehicle K's ECU is the Cortex-M7 image under QEMU,
  // on an SLCAN link (its UART) instead of a ubus channel; 0 = none.
  int target_node = 0;
  std::string target_image;  // greenwave-ecu-m7.elf
  std::string qemu;          // qemu-system-arm, a full path
  int target_icount_shift = 0;
};

struct BusRunOutcome {
  HostOutcome host;
  std::string transport;
  int exit_code = 0;  // 0 ok, 1 run failed, 2 bad input
  std::string error;  // "" when ok
  // Per vehicle: the ECU's task statistics (ecu_stats_json) — in-process nodes asked
  // directly, spawned processes from their --stats-json file; null for attached ECUs.
  std::vector<nlohmann::json> ecu_timing;
  // Frames the ECUs' decoders rejected in their E2E check, summed over every ECU and every
  // power cycle: WRONGCRC, and REPEATED / WRONGSEQUENCE (from ecu_timing's rx_drops_by_reason,
  // plus what in-process nodes counted before a restart).
  std::uint64_t ecu_e2e_bad_crc = 0, ecu_e2e_bad_sequence = 0;
  // Frames the ECUs' SecOC gate dropped before E2E saw them (MAC, freshness, link, length):
  // with SecOC a corrupted SPaT or beacon is rejected there (docs/secoc.md).
  std::uint64_t ecu_secoc_rejected = 0;
  bool ecu_e2e_known = false;  // false: an ECU's statistics are missing (attached, killed)
  nlohmann::json faults;       // the caller's fault report (spec, seed, injected), null = none
  nlohmann::json run_phase;    // RunPhaseMeter::report: CPU, context switches, allocations
};

BusRunOutcome run_bus(const Scenario& s, const BusRunOptions& o);

// Writes transport, clock, ticks, wall time, real-time factor, release jitter, per-ECU
// reports and failures as JSON.
void write_bus_report(const BusRunOutcome& r, const BusRunOptions& o, const std::string& path);

}  // namespace gw::sim

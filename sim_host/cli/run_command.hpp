// `greenwave run`: runs a scenario and writes its results folder.
#pragma once

#include <cstdint>
#include <ostream>
#include <set>
#include <string>

namespace gw::sim {

class HeapProbe;

struct RunOptions {
  std::string scenario;
  std::string out_dir;
  std::string controller = "eco-cacc";
  bool plots = true;
  // Transport: ubus (default, one greenwave-ecu process per vehicle), inproc (the
  // same ECU nodes in this process), socketcan:<prefix>, or direct (EcuApps stepped without
  // frames, the reference run of the strategy issue).
  std::string bus = "ubus";
  std::string clock = "lockstep";  // lockstep | realtime
  bool attach = false;             // ECUs are started by someone else (HIL)
  double attach_timeout_s = 60.0;  // how long to wait for every ECU to join (ubus)
  std::string ecu_binary;          // default: greenwave-ecu next to greenwave
  std::string ecu_target;          // "qemu:K": vehicle K's ECU on the emulated Cortex-M7 (docs/target.md)
  double v2v_latency_ms = 0.0;
  double v2v_jitter_ms = 0.0;
  double v2v_loss = 0.0;
  std::uint64_t seed = 1;
  std::string v2v_outage;          // "<start_s>:<end_s>": every beacon sent in it is lost
  std::string delay_sync;          // "<tick>:<ms>": the host holds tick <tick> back by <ms>
  std::string faults;              // fault spec "key=value,…" (sim_host/faults/fault_spec.hpp), seeded by seed
  double tick_timeout_s = 10.0;    // lockstep wait for EcuTickDone before naming late ECUs
  bool ecu_traces = false;         // every ECU process also writes its own candump log
  bool traces = true;              // the host's candump log per channel (--no-traces: none)
  HeapProbe* heap_probe = nullptr; // the program's allocation counter (bus_report.json run_phase)
  bool deterministic = false;      // ECUs send 0 for host-clock measurements (byte-identical traces)
  bool allow_unstable = false;     // run even if the scenario's CACC gains are not internally stable
  int progress = -1;
  // The World's plant (cli/plant_options.hpp, docs/sumo.md): builtin, sumo (embedded libsumo)
  // or traci:HOST:PORT (a SUMO server); the SUMO network (--sumo-cfg, default the scenario's
  // corridor), the platoon's route in it, sumo-gui instead of embedded SUMO, and a screenshot.
  std::string plant = "builtin";
  std::string sumo_cfg;
  std::string sumo_route = "platoon";
  bool sumo_gui = false;
  std::string sumo_screenshot;
  // --sumo-screenshot-at: greenwave time of the screenshot, the view centred on the platoon's
  // middle vehicle (< 0: at the end, the whole network in view).
  double sumo_screenshot_at_s = -1.0;
  // The options given on the command line ("--v2v-loss", ...): one that does not apply to the
  // chosen controller/transport is refused rather than ignored.
  std::set<std::string> given;
};

// Checks the options against each other; "" when they fit, else the message (exit 2).
std::string validate_run_options(const RunOptions& opt);
struct Scenario;
// Checks the options against the scenario: --delay-sync's tick within the run's ticks and its
// hold, --v2v-latency-ms + --v2v-jitter-ms, and --v2v-outage's start within the run's
// duration (route.t_max_s). "" or the message (exit 2).
std::string validate_run_for_scenario(const RunOptions& opt, const Scenario& s);
// "" when the scenario's CACC gains are internally stable for every vehicle class of the
// platoon (sim_host/analysis, as `greenwave stability` computes it), else the message.
std::string unstable_gains(const Scenario& s);

// The output folder, checked before anything is written: not the source tree (or a folder of
// it), and replaceable by a staged folder (sim_host/results/staged_folder.hpp: a directory or
// absent, empty or a results folder, its parent writable). Nothing is written into it: a
// command writes beside it and renames its folder into place when it has finished.
// "" or the message "--out DIR: …".
std::string check_out_dir(const std::string& dir);

class StagedFolder;
// A run that failed or was interrupted: what it wrote moves to <out>.incomplete and --out stays
// as it was; prints where, naming the contents with `what` ("… are", "… is"). Returns 1.
int keep_failed_run(StagedFolder& folder, const std::string& what, std::ostream& err);

// Returns the process exit code (0 ok, 1 run failed, 2 bad input).
int run_command(const RunOptions& opt, std::ostream& out, std::ostream& err);

}  // namespace gw::sim

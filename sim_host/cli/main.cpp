// greenwave — host CLI. Thin: parses arguments and calls the command functions.
#include <iostream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "sim_host/analysis/stability_report.hpp"
#include "sim_host/baseline/baseline_command.hpp"
#include "sim_host/bus_run/run_phase_meter.hpp"
#include "sim_host/heap_guard/heap_guard.hpp"
#include "sim_host/cli/cli_checks.hpp"
#include "sim_host/cli/compare_command.hpp"
#include "sim_host/cli/run_command.hpp"
#include "sim_host/cli/target_command.hpp"
#include "sim_host/planning/plan_command.hpp"
#include "sim_host/profile/profile_report.hpp"
#include "sim_host/scenario/gain_presets.hpp"
#include "sim_host/scenario/scenario_loader.hpp"

namespace {

// The host's run-phase allocations in bus_report.json come from the heap guard linked here
// (the same counter as the ECU image's). The first one is reported there, not on stderr.
class HeapGuardProbe final : public gw::sim::HeapProbe {
 public:
  void arm() override { gw::sim::heap_guard::arm(false); }
  void disarm() override { gw::sim::heap_guard::disarm(); }
  std::uint64_t allocations() const override { return gw::sim::heap_guard::allocations(); }
  std::uint64_t bytes() const override { return gw::sim::heap_guard::bytes(); }
  std::string first_allocation() const override { return gw::sim::heap_guard::first_allocation(); }
};

int plan_main(const std::string& scenario, int vehicle, const std::string& out_csv, bool in_platoon) {
  gw::sim::Scenario s;
  try {
    s = gw::sim::load_scenario(scenario);
  } catch (const gw::sim::ScenarioError& e) {
    fmt::print(stderr, "greenwave: scenario error: {}\n", e.what());
    return 2;
  }
  if (const std::string e = gw::sim::bus_section_refusal(
          s, in_platoon ? "greenwave plan --in-platoon (the platoon's planning, computed here without a bus)"
                        : "greenwave plan (one vehicle's DP plan, computed here without a bus)");
      !e.empty()) {
    fmt::print(stderr, "greenwave: {}\n", e);
    return 2;
  }
  if (vehicle < 1 || vehicle > static_cast<int>(s.platoon.size())) {
    fmt::print(stderr, "greenwave: --vehicle {} is outside the platoon (1..{})\n", vehicle, s.platoon.size());
    return 2;
  }
  return in_platoon ? gw::sim::run_platoon_plan_command(s, vehicle, out_csv, std::cout)
                    : gw::sim::run_plan_command(s, vehicle, out_csv, std::cout);
}

int stability_main(const std::string& preset, int gains_given, double kp, double kd, double ka, double h, double tau,
                   double delay, double acc_h, const std::string& csv) {
  gw::sim::CaccGains g{kp, kd, ka};
  if (preset == "custom" && gains_given != 3) {
    fmt::print(stderr, "greenwave: --gains custom needs --kp, --kd and --ka\n");
    return 2;
  }
  if (preset != "custom" && gains_given > 0) {
    fmt::print(stderr, "greenwave: --kp/--kd/--ka apply only with --gains custom (the preset '{}' has its own)\n", preset);
    return 2;
  }
  if (preset != "custom") {
    const auto* p = gw::sim::find_gain_preset(preset);
    if (!p) {
      fmt::print(stderr, "greenwave: unknown gain preset '{}' (expected {} or custom)\n", preset,
                 gw::sim::gain_preset_names());
      return 2;
    }
    g = *p;
  }
  return gw::sim::run_stability_command(g, h, tau, delay, csv, std::cout, acc_h);
}

}  // namespace

int main(int argc, char** argv) {
  using gw::cli::Bound;
  using gw::cli::finite_number;
  CLI::App app{"greenwave — Eco-CACC platoon firmware and host simulator"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "greenwave " GREENWAVE_VERSION);
  auto* help_cmd = app.add_subcommand("help", "print this help (greenwave <command> --help for one command)");

  gw::sim::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a scenario end to end and write its results folder");
  run_cmd->add_option("--scenario", run.scenario, "bundled scenario name (paper-I, paper-II) or a .toml path")->required();
  run_cmd->add_option("--out", run.out_dir, "results folder")->required();
  run_cmd->add_option("--controller", run.controller, "eco-cacc (default) or baseline (no planner)");
  run_cmd->add_flag("!--no-plots", run.plots, "skip the figures");
  run_cmd->add_option("--bus", run.bus,
                      "transport: ubus (default: one greenwave-ecu process per vehicle on the user-space bus), "
                      "inproc (the ECU nodes in this process), socketcan:<prefix> (<prefix>1..N), direct (no frames)");
  run_cmd->add_option("--clock", run.clock, "lockstep (default) or realtime");
  run_cmd->add_flag("--attach", run.attach, "do not start the ECUs: attach to ECUs started by someone else (HIL)");
  run_cmd->add_option("--attach-timeout-s", run.attach_timeout_s,
                      "ubus: wait this long for every ECU to join its channel (spawned or attached)")
      ->check(finite_number(Bound::positive));
  run_cmd->add_option("--ecu-binary", run.ecu_binary, "the ECU executable to start (default: greenwave-ecu next to greenwave)");
  run_cmd->add_option("--ecu-target", run.ecu_target,
                      "qemu:K: vehicle K's ECU is the Cortex-M7 image (cortex-m7 preset) under QEMU's mps2-an500, on "
                      "SLCAN, beside greenwave-ecu processes on ubus (docs/target.md)");
  run_cmd->add_option("--v2v-latency-ms", run.v2v_latency_ms, "V2V relay latency beyond the one-tick minimum [ms]")
      ->check(finite_number(Bound::non_negative));
  run_cmd->add_option("--v2v-jitter-ms", run.v2v_jitter_ms, "uniform V2V jitter on top of the latency [ms]")
      ->check(finite_number(Bound::non_negative));
  run_cmd->add_option("--v2v-loss", run.v2v_loss, "probability that a V2V beacon is lost [0..1]")
      ->check(finite_number(Bound::unit_interval));
  run_cmd->add_option("--seed", run.seed, "seed of the V2V loss/jitter draws (same seed, same run)")
      ->check(gw::cli::decimal_unsigned());
  run_cmd->add_option("--v2v-outage", run.v2v_outage, "fault: every beacon sent in <start_s>:<end_s> is lost");
  run_cmd->add_option("--delay-sync", run.delay_sync, "fault: hold run tick <tick> back by <ms> (<tick>:<ms>)");
  run_cmd->add_option("--faults", run.faults,
                      "fault spec key=value,... (seeded by --seed; docs/campaigns.md): CAN drop/dup/delay/flip/crc/"
                      "counter per direction, babble, silence, V2V bursts/reorder/stale, SPaT loss/outage, radar "
                      "dropout/noise, ecu.restart=<node>@<t_s>");
  run_cmd->add_option("--tick-timeout-s", run.tick_timeout_s, "lockstep: wait this long for every EcuTickDone")
      ->check(finite_number(Bound::positive));
  run_cmd->add_option("--plant", run.plant, "builtin (default), sumo (embedded libsumo) or traci:HOST:PORT (docs/sumo.md)");
  run_cmd->add_option("--sumo-cfg", run.sumo_cfg, "SUMO config of your own network (default: the scenario's corridor)");
  run_cmd->add_option("--sumo-route", run.sumo_route, "route the platoon drives in the SUMO network (default: platoon)");
  run_cmd->add_flag("--sumo-gui", run.sumo_gui, "with --plant sumo: run sumo-gui (through libtraci) instead of embedded SUMO");
  run_cmd->add_option("--sumo-screenshot", run.sumo_screenshot, "with --sumo-gui: save the view to this image at the end");
  run_cmd->add_option("--sumo-screenshot-at", run.sumo_screenshot_at_s,
                      "with --sumo-screenshot: take it at this time [s], the view on the platoon's middle vehicle");
  run_cmd->add_flag("--ecu-traces", run.ecu_traces, "every ECU process also writes its own candump log");
  run_cmd->add_flag("!--no-traces", run.traces, "do not write the host's candump log per channel (<out>/can/)");
  run_cmd->add_flag("--allow-unstable", run.allow_unstable,
                    "run even when the scenario's CACC gains are not internally stable (greenwave stability)");
  run_cmd->add_flag("--deterministic", run.deterministic,
                    "ECUs put 0 in the host-clock measurement fields (EcuTickDone exec time/overrun, EcuStatus "
                    "load/misses): two lockstep runs then give byte-identical traces apart from timestamps");
  run_cmd->add_option("--progress", run.progress,
                      "live progress line on stderr: -1 auto (only when stderr is a terminal), 0 off, 1 on")
      ->check(CLI::IsMember({-1, 0, 1}));

  std::string plan_scenario, plan_csv;
  int plan_vehicle = 1;
  auto* plan_cmd = app.add_subcommand("plan", "solve the DP for one vehicle and write its trajectory table");
  plan_cmd->add_option("--scenario", plan_scenario, "scenario name or .toml path")->required();
  plan_cmd->add_option("--vehicle", plan_vehicle, "1-based platoon index")->required();
  plan_cmd->add_option("--out", plan_csv, "CSV file (s_m,v_mps,t_s,a_mps2)")->required();
  bool plan_in_platoon = false;
  plan_cmd->add_flag("--in-platoon", plan_in_platoon,
                     "the vehicle's part of its platoon's planning, as a run makes it (behind its predecessor), "
                     "instead of its plan alone");

  std::string tcal_scenario, tcal_out;
  int tcal_vehicle = 1;
  bool tcal_deterministic = false;
  auto* tcal_cmd = app.add_subcommand("target-calibration",
                                      "write one vehicle's calibration sector for the target ECU image (docs/target.md)");
  tcal_cmd->add_option("--scenario", tcal_scenario, "scenario name or .toml path")->required();
  tcal_cmd->add_option("--vehicle", tcal_vehicle, "1-based platoon index")->required();
  tcal_cmd->add_option("--out", tcal_out, "calibration file (QEMU: -device loader,file=F,addr=0x00200000)")->required();
  tcal_cmd->add_flag("--deterministic", tcal_deterministic, "the image sends 0 in its measurement fields");

  std::string preset = "paper", stab_csv;
  double kp = 0.0, kd = 0.0, ka = 0.0, h = 0.7, tau = 0.1, delay = 0.0, acc_h = 0.0;
  auto* stab_cmd = app.add_subcommand("stability", "internal and string stability of a CACC gain set");
  stab_cmd->add_option("--gains", preset, "paper, tuned or custom (with --kp --kd --ka)");
  auto* kp_opt = stab_cmd->add_option("--kp", kp, "custom gain (with --gains custom)")->check(gw::cli::finite_any());
  auto* kd_opt = stab_cmd->add_option("--kd", kd, "custom gain (with --gains custom)")->check(gw::cli::finite_any());
  auto* ka_opt = stab_cmd->add_option("--ka", ka, "custom gain (with --gains custom)")->check(gw::cli::finite_any());
  stab_cmd->add_option("--headway", h, "time headway h [s]")->check(finite_number(Bound::positive));
  stab_cmd->add_option("--lag", tau, "driveline lag tau [s]")->check(finite_number(Bound::positive));
  stab_cmd->add_option("--delay", delay, "V2V delay theta [s]")->check(finite_number(Bound::non_negative));
  stab_cmd->add_option("--acc-headway", acc_h, "also analyse the radar-only ACC fallback at this headway [s]")->check(finite_number(Bound::non_negative));
  stab_cmd->add_option("--csv", stab_csv, "write |Gamma(jw)| to this CSV (plot with tools/plot_stability.py)");

  std::string cmp_ref, cmp_other;
  auto* cmp_cmd = app.add_subcommand("compare", "relative changes between two runs (e.g. paper-I -> paper-II) beside the paper's");
  cmp_cmd->add_option("reference", cmp_ref, "results folder of the reference run (paper-I)")->required();
  cmp_cmd->add_option("other", cmp_other, "results folder of the other run (paper-II)")->required();

  gw::sim::BaselineOptions base;
  auto* base_cmd = app.add_subcommand("baseline", "the same platoon driven by SUMO's Krauss and CACC models (no eco-driving), "
                                                  "energy from greenwave's model; a results folder like a run's (docs/sumo.md)");
  base_cmd->add_option("--scenario", base.scenario, "bundled scenario name (paper-I, paper-II) or a .toml path")->required();
  base_cmd->add_option("--out", base.out_dir, "results folder")->required();
  base_cmd->add_option("--against", base.against, "results folder of a greenwave run of the scenario: print both side by side");
  base_cmd->add_flag("!--no-plots", base.plots, "skip the figures");
  base_cmd->allow_extras();  // run's options are refused by name (baseline_command)

  std::string prof_dir;
  auto* prof_cmd = app.add_subcommand("profile", "timing and memory profile of a bus run's ECUs, PASS/FAIL against the task table");
  prof_cmd->add_option("run_dir", prof_dir, "results folder of a bus run (its ecu/*.json)")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (*help_cmd) {
    std::cout << app.get_formatter()->make_help(&app, "greenwave", CLI::AppFormatMode::Normal);
    return 0;
  }
  // Which options were given on the command line: an option that does not apply to the
  // chosen mode is refused (run_command), not ignored.
  for (const auto* o : run_cmd->get_options())
    if (o->count() > 0 && !o->get_lnames().empty()) run.given.insert("--" + o->get_lnames().front());
  HeapGuardProbe heap_probe;
  run.heap_probe = &heap_probe;
  if (*run_cmd) return gw::sim::run_command(run, std::cout, std::cerr);
  if (*base_cmd) {
    base.extras = base_cmd->remaining();
    for (const auto* o : run_cmd->get_options())
      if (!o->get_lnames().empty()) base.run_options.insert("--" + o->get_lnames().front());
    return gw::sim::baseline_command(base, std::cout, std::cerr);
  }
  if (*cmp_cmd) return gw::sim::compare_command(cmp_ref, cmp_other, std::cout, std::cerr);
  if (*prof_cmd) return gw::sim::profile_command(prof_dir, std::cout, std::cerr);
  if (*plan_cmd) return plan_main(plan_scenario, plan_vehicle, plan_csv, plan_in_platoon);
  if (*tcal_cmd) return gw::sim::target_calibration_command(tcal_scenario, tcal_vehicle, tcal_out, tcal_deterministic, std::cerr);
  if (*stab_cmd)
    return stability_main(preset, static_cast<int>((kp_opt->count() > 0) + (kd_opt->count() > 0) + (ka_opt->count() > 0)), kp, kd, ka, h, tau, delay,
                          acc_h, stab_csv);
  return 2;
}

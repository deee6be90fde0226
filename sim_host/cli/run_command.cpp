#include "sim_host/cli/run_command.hpp"

#include <cmath>
#include <cstdlib>
#include <memory>
#include <iostream>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "sim_host/faults/fault_injector.hpp"
#include "sim_host/results/summary_writer.hpp"
#include "sim_host/runner/baseline_run.hpp"
#include "sim_host/bus_run/bus_run.hpp"
#include "sim_host/runner/platoon_run.hpp"
#include "sim_host/scenario/scenario_loader.hpp"

namespace gw::sim {

namespace {

int plot(const RunOptions& opt, std::ostream& err) {
  if (!opt.plots) return 0;
  // Figures are drawn by matplotlib (Debian's python3-matplotlib, for /usr/bin/python3).
  const std::string cmd = fmt::format("/usr/bin/python3 {}/tools/plot_results.py '{}'", GREENWAVE_SOURCE_DIR, opt.out_dir);
  std::cout.flush();  // the plot script writes to the same stdout: keep the order
  if (std::system(cmd.c_str()) != 0) {
    fmt::print(err, "greenwave: plotting failed (results are written; run tools/plot_results.py by hand)\n");
    return 1;
  }
  return 0;
}

bool parse_pair(const std::string& text, double& a, double& b) {
  const auto c = text.find(':');
  if (c == std::string::npos) return false;
  try {
    std::size_t i = 0, j = 0;
    a = std::stod(text.substr(0, c), &i);
    b = std::stod(text.substr(c + 1), &j);
    return i == c && j == text.size() - c - 1;
  } catch (const std::exception&) {
    return false;
  }
}

void write_results(const RunResult& r, const std::string& dir) {
  std::filesystem::create_directories(dir);
  write_summary_json(r, dir + "/summary.json");
  write_timeseries_csv(r, dir + "/timeseries");
  std::ofstream txt(dir + "/summary.txt");
  print_summary(r, txt);
}

// The command that replays a faulted run: the same scenario, transport, seed and faults.
std::string replay_command(const RunOptions& opt, const FaultSpec& f) {
  std::string cmd = fmt::format("greenwave run --scenario '{}' --out '{}' --bus {} --clock {} --seed {}", opt.scenario,
                                opt.out_dir, opt.bus, opt.clock, opt.seed);
  if (opt.v2v_latency_ms > 0) cmd += fmt::format(" --v2v-latency-ms {}", opt.v2v_latency_ms);
  if (opt.v2v_jitter_ms > 0) cmd += fmt::format(" --v2v-jitter-ms {}", opt.v2v_jitter_ms);
  if (opt.v2v_loss > 0) cmd += fmt::format(" --v2v-loss {}", opt.v2v_loss);
  if (!opt.v2v_outage.empty()) cmd += fmt::format(" --v2v-outage {}", opt.v2v_outage);
  if (!opt.delay_sync.empty()) cmd += fmt::format(" --delay-sync {}", opt.delay_sync);
  return cmd + fmt::format(" --faults '{}'", to_text(f));
}

// --faults: parsed, checked against the scenario and the transport, the V2V keys applied to
// the radio, and the injector put at the host's fault seam.
bool prepare_faults(const RunOptions& opt, const Scenario& s, BusRunOptions& b, std::shared_ptr<FaultInjector>& inj,
                    std::string& error) {
  auto spec = parse_fault_spec(opt.faults, error);
  if (!spec) return false;
  const int n = static_cast<int>(s.platoon.size());
  for (const auto& [key, ch] : {std::pair{"can.channel", spec->can_channel}, std::pair{"can.babble_channel", spec->babble_channel},
                                std::pair{"can.silence_channel", spec->silence_channel},
                                std::pair{"radar.channel", spec->radar_channel}, std::pair{"ecu.restart", spec->restart_node}})
    if (ch > n) {
      error = fmt::format("--faults {}: node {} is outside the platoon (1..{})", key, ch, n);
      return false;
    }
  if (spec->restart_node > 0 && b.bus != "inproc") {
    error = fmt::format("--faults ecu.restart needs --bus inproc (the in-process ECUs are power-cycled between ticks), "
                        "not --bus {}", b.bus);
    return false;
  }
  auto both = [&](const char* key, bool spec_has, bool flag_has) {
    if (spec_has && flag_has) error = fmt::format("--faults {} and its command-line flag are both given; use one", key);
    return !(spec_has && flag_has);
  };
  if (!both("v2v.loss", spec->v2v_loss.has_value(), opt.v2v_loss > 0) ||
      !both("v2v.latency_ms", spec->v2v_latency_ms.has_value(), opt.v2v_latency_ms > 0) ||
      !both("v2v.jitter_ms", spec->v2v_jitter_ms.has_value(), opt.v2v_jitter_ms > 0) ||
      !both("v2v.outage", spec->v2v_outage.has_value(), !opt.v2v_outage.empty()))
    return false;
  if (spec->v2v_loss) b.host.v2v.loss = *spec->v2v_loss;
  if (spec->v2v_latency_ms) b.host.v2v.latency_s = *spec->v2v_latency_ms / 1000.0;
  if (spec->v2v_jitter_ms) b.host.v2v.jitter_s = *spec->v2v_jitter_ms / 1000.0;
  if (spec->v2v_outage) {
    b.host.v2v.loss_window_start_s = spec->v2v_outage->start_s;
    b.host.v2v.loss_window_end_s = spec->v2v_outage->end_s;
  }
  const int beacon_every = static_cast<int>(std::max(1L, std::lround(1.0 / (s.rates.v2v_hz * s.rates.control_period_s))));
  inj = std::make_shared<FaultInjector>(*spec, n, opt.seed, beacon_every);
  b.host.faults = inj;
  return true;
}

// The platoon as ECUs on a bus (sim_host/bus_run/bus_run.hpp). Whatever happens, the results
// and traces recorded so far are written before returning.
int run_on_bus(const RunOptions& opt, const Scenario& s, std::ostream& out, std::ostream& err) {
  BusRunOptions b;
  b.bus = opt.bus;
  b.attach = opt.attach;
  b.attach_timeout_s = opt.attach_timeout_s;
  b.ecu_binary = opt.ecu_binary;
  b.scenario_arg = opt.scenario;
  b.out_dir = opt.out_dir;
  b.ecu_traces = opt.ecu_traces;
  b.deterministic = opt.deterministic;
  b.progress = opt.progress < 0 ? ::isatty(STDOUT_FILENO) != 0 : opt.progress > 0;
  if (opt.clock == "lockstep") {
    b.host.clock = ClockMode::lockstep;
  } else if (opt.clock == "realtime") {
    b.host.clock = ClockMode::realtime;
  } else {
    fmt::print(err, "greenwave: --clock must be lockstep or realtime, not '{}'\n", opt.clock);
    return 2;
  }
  if (opt.v2v_loss < 0.0 || opt.v2v_loss > 1.0 || opt.v2v_latency_ms < 0.0 || opt.v2v_jitter_ms < 0.0) {
    fmt::print(err, "greenwave: --v2v-loss must be in [0, 1], latency and jitter ≥ 0\n");
    return 2;
  }
  b.host.v2v.latency_s = opt.v2v_latency_ms / 1000.0;
  b.host.v2v.jitter_s = opt.v2v_jitter_ms / 1000.0;
  b.host.v2v.loss = opt.v2v_loss;
  b.host.v2v.seed = opt.seed;
  b.host.tick_timeout_s = opt.tick_timeout_s;
  if (!opt.v2v_outage.empty() &&
      !parse_pair(opt.v2v_outage, b.host.v2v.loss_window_start_s, b.host.v2v.loss_window_end_s)) {
    fmt::print(err, "greenwave: --v2v-outage expects <start_s>:<end_s>, not '{}'\n", opt.v2v_outage);
    return 2;
  }
  if (!opt.delay_sync.empty()) {
    double tick = 0.0, ms = 0.0;
    if (!parse_pair(opt.delay_sync, tick, ms) || tick < 0.0 || ms < 0.0) {
      fmt::print(err, "greenwave: --delay-sync expects <tick>:<ms>, not '{}'\n", opt.delay_sync);
      return 2;
    }
    b.host.delay_sync_tick = static_cast<long>(tick);
    b.host.delay_sync_s = ms / 1000.0;
  }
  std::shared_ptr<FaultInjector> injector;
  if (!opt.faults.empty()) {
    std::string ferr;
    if (!prepare_faults(opt, s, b, injector, ferr)) {
      fmt::print(err, "greenwave: {}\n", ferr);
      return 2;
    }
    fmt::print(out, "faults: {} (seed {})\nreplay: {}\n", to_text(injector->spec()), opt.seed, replay_command(opt, injector->spec()));
  }
  std::filesystem::create_directories(opt.out_dir);
  BusRunOutcome o = run_bus(s, b);
  if (injector) {
    o.faults = {{"spec", to_text(injector->spec())}, {"seed", opt.seed}, {"replay", replay_command(opt, injector->spec())},
                {"injected", to_json(injector->counts())}};
    const auto& c = injector->counts();
    fmt::print(out,
               "faults injected: host->ECU {} corrupted, {} dropped, {} duplicated, {} delayed; ECU->host {} corrupted, "
               "{} dropped, {} duplicated, {} delayed; {} silenced, {} babble, V2V {} burst-lost {} reordered {} stale, "
               "SPaT {} lost, radar {} dropouts, {} restarts\n",
               c.corrupted(0), c.dropped[0], c.duplicated[0], c.delayed[0], c.corrupted(1), c.dropped[1], c.duplicated[1],
               c.delayed[1], c.silenced, c.babble_frames, c.v2v_burst_lost, c.v2v_reordered, c.v2v_stale, c.spat_lost,
               c.radar_dropouts, c.restarts);
    fmt::print(out, "E2E rejected: by the ECUs {} (must: >= {}), by the host {} (must: >= {})\n",
               o.ecu_e2e_known ? std::to_string(o.ecu_e2e_bad_crc + o.ecu_e2e_bad_sequence) : std::string("unknown"),
               c.e2e_must_reject(0), o.host.host_e2e_bad_crc + o.host.host_e2e_bad_sequence, c.e2e_must_reject(1));
  }
  if (o.exit_code == 2) {
    fmt::print(err, "greenwave: {}\n", o.error);
    return 2;
  }
  const bool ran = o.host.hold_ticks > 0 || o.host.run_ticks > 0;
  if (ran) {
    write_results(o.host.result, opt.out_dir);
    write_bus_report(o, b, opt.out_dir + "/bus_report.json");
  }
  if (o.exit_code != 0) {
    fmt::print(err, "greenwave: run failed: {}\n", o.error);
    if (ran)
      fmt::print(err, "greenwave: results up to t = {:.2f} s and the candump traces are in {}\n",
                 o.host.result.simulated_s, opt.out_dir);
    return 1;
  }
  for (const auto& v : o.host.result.vehicles) fmt::print(out, "{}\n", v.decision);
  print_summary(o.host.result, out);
  const double run_wall = o.host.wall_s - o.host.planning_wall_s;
  fmt::print(out, "transport {} ({}): {} hold + {} run ticks, planning {:.2f} s, run {:.2f} s wall, x{:.1f} real time\n",
             o.host.result.transport, opt.clock, o.host.hold_ticks, o.host.run_ticks, o.host.planning_wall_s, run_wall,
             run_wall > 0 ? o.host.result.simulated_s / run_wall : 0.0);
  if (b.host.clock == ClockMode::realtime)
    fmt::print(out, "release jitter: max {:.0f} us, mean {:.0f} us over {} ticks; ECU deadline misses {}\n",
               o.host.release.max_late_us, o.host.release.mean_late_us, o.host.release.ticks, [&] {
                 std::uint64_t m = 0;
                 for (const auto& e : o.host.ecus) m += e.deadline_misses;
                 return m;
               }());
  fmt::print(out, "results: {}/summary.json, summary.txt, timeseries/, bus_report.json, can/gwNN.log\n", opt.out_dir);
  return plot(opt, err);
}

}  // namespace

int run_command(const RunOptions& opt, std::ostream& out, std::ostream& err) {
  Scenario s;
  try {
    s = load_scenario(opt.scenario);
  } catch (const ScenarioError& e) {
    fmt::print(err, "greenwave: scenario error: {}\n", e.what());
    return 2;
  }
  if (!opt.faults.empty() && (opt.controller == "baseline" || opt.bus == "direct")) {
    fmt::print(err, "greenwave: --faults acts on the frames of a bus run; it does not apply to {}\n",
               opt.controller == "baseline" ? "--controller baseline" : "--bus direct");
    return 2;
  }
  RunResult r;
  if (opt.controller == "baseline") {
    r = run_baseline(s, s.route.t_max_s);
  } else if (opt.controller == "eco-cacc" && opt.bus == "direct") {
    try {
      r = run_platoon(s);
    } catch (const std::runtime_error& e) {
      fmt::print(err, "greenwave: run failed: {}\n", e.what());
      return 1;
    }
    r.transport = "direct";
    for (const auto& v : r.vehicles) fmt::print(out, "{}\n", v.decision);
  } else if (opt.controller == "eco-cacc") {
    return run_on_bus(opt, s, out, err);
  } else {
    fmt::print(err, "greenwave: unknown controller '{}'\n", opt.controller);
    return 2;
  }
  std::filesystem::create_directories(opt.out_dir);
  write_summary_json(r, opt.out_dir + "/summary.json");
  write_timeseries_csv(r, opt.out_dir + "/timeseries");
  {
    std::ofstream txt(opt.out_dir + "/summary.txt");
    print_summary(r, txt);
  }
  print_summary(r, out);
  fmt::print(out, "results: {}/summary.json, summary.txt, timeseries/\n", opt.out_dir);
  return plot(opt, err);
}

}  // namespace gw::sim

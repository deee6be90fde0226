#include "sim_host/cli/run_command.hpp"
#include "sim_host/cli/ecu_target_option.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <iostream>
#include <filesystem>

#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "sim_host/analysis/stability_analysis.hpp"
#include "sim_host/faults/fault_injector.hpp"
#include "sim_host/results/staged_folder.hpp"
#include "sim_host/results/summary_writer.hpp"
#include "sim_host/runner/baseline_run.hpp"
#include "sim_host/bus_run/bus_run.hpp"
#include "sim_host/cli/plant_options.hpp"
#include "sim_host/world/sumo_plant.hpp"
#include "sim_host/runner/platoon_run.hpp"
#include "sim_host/scenario/scenario_loader.hpp"

namespace gw::sim {

namespace {

// The longest --attach-timeout-s and --tick-timeout-s, one day (ours): a wait that long is a
// hang; it also keeps the deadline, counted in nanoseconds, far from overflowing.
constexpr double kMaxWaitS = 86400.0;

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

// summary.json first (it says whether the run is complete), then the rest. "" or the
// reason nothing more could be written (a full disk, a folder removed under us).
std::string write_results(const RunResult& r, const std::string& dir) {
  try {
    write_summary_json(r, dir + "/summary.json");
    write_timeseries_csv(r, dir + "/timeseries");
    write_summary_txt(r, dir + "/summary.txt");
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

bool given(const RunOptions& o, const char* name) { return o.given.count(name) > 0; }

// The first of `names` that was given, or nullptr.
const char* first_given(const RunOptions& o, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (given(o, n)) return n;
  return nullptr;
}

// Options that only a run with frames between the host and the ECUs uses.
constexpr std::initializer_list<const char*> kBusOptions = {
    "--clock",    "--attach",     "--attach-timeout-s", "--ecu-binary",     "--v2v-latency-ms",
    "--v2v-jitter-ms", "--v2v-loss", "--seed",          "--v2v-outage",     "--delay-sync",
    "--tick-timeout-s", "--ecu-traces", "--deterministic", "--progress", "--no-traces", "--ecu-target"};

}  // namespace

std::string check_out_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  if (dir.empty()) return "--out: empty path";
  std::error_code ec;
  const fs::path out(dir);
  const fs::path src = fs::weakly_canonical(GREENWAVE_SOURCE_DIR, ec);
  const fs::path target = fs::weakly_canonical(fs::absolute(out, ec), ec);
  if (!src.empty() && !target.empty()) {
    const auto rel = target.lexically_relative(src);
    const std::string first = rel.empty() ? std::string() : rel.begin()->string();
    const bool in_sources = first == "." || first == "firmware" || first == "hal" || first == "sim_host" ||
                            first == "tests" || first == "tools" || first == "docs" || first == "can_dbc" ||
                            first == "cmake" || first == ".git";
    if (in_sources)
      return fmt::format("--out {}: is the source tree or one of its folders ({}); write results elsewhere, "
                         "e.g. results/NAME",
                         dir, src.string());
  }
  if (std::string e = StagedFolder::check(dir); !e.empty()) return fmt::format("--out {}: {}", dir, e);
  return {};
}

namespace {

bool parse_unsigned(const std::string& text, long& out) {
  if (text.empty() || text.size() > 12) return false;
  for (char c : text)
    if (c < '0' || c > '9') return false;
  out = std::stol(text);
  return true;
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
                                std::pair{"radar.channel", spec->radar_channel}, std::pair{"ecu.restart", spec->restart_node},
                                std::pair{"ecu.stall", spec->stall_node}})
    if (ch > n) {
      error = fmt::format("--faults {}: node {} is outside the platoon (1..{})", key, ch, n);
      return false;
    }
  if (spec->spat_change.active()) {
    const int lights = static_cast<int>(s.lights.size());
    if (spec->spat_change.light > lights) {
      error = fmt::format("--faults spat.change_light: light {} is not on the route (1..{}; 0 = every light)",
                          spec->spat_change.light, lights);
      return false;
    }
    if (opt.plant != "builtin") {
      error = fmt::format("--faults spat.change_*: changes greenwave's own lights; with --plant {} the lights are "
                          "SUMO's programs", opt.plant);
      return false;
    }
    if (!changes_anything(s.lights, spec->spat_change)) {
      error = "--faults spat.change_*: the new program is the old one (shift a multiple of the cycle, same durations)";
      return false;
    }
    b.host.light_change = spec->spat_change;
  }
  const bool inproc = b.bus == "inproc";
  const bool ubus = b.bus == "ubus" || b.bus.rfind("ubus:", 0) == 0;
  if (spec->restart_node > 0 && !(inproc || (ubus && !b.attach))) {
    error = fmt::format("--faults ecu.restart needs --bus inproc (the in-process ECUs are power-cycled between ticks) or "
                        "ubus with ECU processes it starts (killed and started again), not --bus {}{}",
                        b.bus, b.attach ? " --attach" : "");
    return false;
  }
  if (spec->stall_node > 0 && (inproc || b.attach || b.host.clock != ClockMode::realtime)) {
    error = fmt::format("--faults ecu.stall needs ECU processes this run starts (--bus ubus or socketcan, no --attach) "
                        "and --clock realtime (in lockstep the host just waits for the stalled ECU), not --bus {} "
                        "--clock {}{}",
                        b.bus, opt.clock, b.attach ? " --attach" : "");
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
  if (spec->v2v_latency_ms || spec->v2v_jitter_ms) {
    const double ms = spec->v2v_latency_ms.value_or(opt.v2v_latency_ms) + spec->v2v_jitter_ms.value_or(opt.v2v_jitter_ms);
    if (ms > s.route.t_max_s * 1000.0) {
      error = fmt::format("--faults v2v.latency_ms + v2v.jitter_ms = {} ms: a beacon delayed longer than the whole run "
                          "({} ms: route.t_max_s = {} s of {}) is never delivered",
                          ms, s.route.t_max_s * 1000.0, s.route.t_max_s, s.source_path);
      return false;
    }
  }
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

}  // namespace

int keep_failed_run(StagedFolder& folder, const std::string& what, std::ostream& err) {
  std::string move_error;
  const std::string kept = folder.keep_incomplete(move_error);
  if (kept.empty())
    fmt::print(err, "greenwave: {} in {} ({}); {} is left as it was\n", what, folder.path(), move_error,
               folder.final_path());
  else
    fmt::print(err, "greenwave: {} in {}; {} is left as it was\n", what, kept, folder.final_path());
  return 1;
}

namespace {

// A run that failed before it had results: SUMO's work files, if SUMO ran, are kept as
// above; an empty staging folder is removed. Returns 1.
int drop_or_keep(StagedFolder& folder, std::ostream& err) {
  if (folder.path().empty()) return 1;
  std::error_code ec;
  if (std::filesystem::is_empty(folder.path(), ec)) {
    folder.discard();
    return 1;
  }
  return keep_failed_run(folder, "what it wrote (sumo/) is", err);
}

// The platoon as ECUs on a bus (sim_host/bus_run/bus_run.hpp). It writes into the staging
// folder beside --out (the ECU processes too: ecu/); a finished run moves it into place, a
// failed or interrupted one keeps it as <out>.incomplete with the results and traces recorded
// so far, and a run refused by the bus (exit 2) removes it.
int run_on_bus(const RunOptions& opt, const Scenario& s, const EcuTarget& target, std::ostream& out, std::ostream& err) {
  BusRunOptions b;
  b.target_node = target.node;
  b.target_image = target.image;
  b.qemu = target.qemu;
  b.bus = opt.bus;
  b.attach = opt.attach;
  b.attach_timeout_s = opt.attach_timeout_s;
  b.ecu_binary = opt.ecu_binary;
  b.scenario_arg = opt.scenario;
  b.ecu_traces = opt.ecu_traces;
  b.traces = opt.traces;
  b.heap_probe = opt.heap_probe;
  b.deterministic = opt.deterministic;
  b.progress = opt.progress < 0 ? ::isatty(STDERR_FILENO) != 0 : opt.progress > 0;
  b.host.clock = opt.clock == "realtime" ? ClockMode::realtime : ClockMode::lockstep;
  b.host.v2v.latency_s = opt.v2v_latency_ms / 1000.0;
  b.host.v2v.jitter_s = opt.v2v_jitter_ms / 1000.0;
  b.host.v2v.loss = opt.v2v_loss;
  b.host.v2v.seed = opt.seed;
  b.host.tick_timeout_s = opt.tick_timeout_s;
  if (!opt.v2v_outage.empty())
    (void)parse_pair(opt.v2v_outage, b.host.v2v.loss_window_start_s, b.host.v2v.loss_window_end_s);
  if (!opt.delay_sync.empty()) {
    const auto c = opt.delay_sync.find(':');
    long tick = 0;
    (void)parse_unsigned(opt.delay_sync.substr(0, c), tick);
    b.host.delay_sync_tick = tick;
    b.host.delay_sync_s = std::stod(opt.delay_sync.substr(c + 1)) / 1000.0;
  }
  std::shared_ptr<FaultInjector> injector;
  if (!opt.faults.empty()) {
    std::string ferr;
    if (!prepare_faults(opt, s, b, injector, ferr)) {
      fmt::print(err, "greenwave: {}\n", ferr);
      return 2;
    }
  }
  StagedFolder folder;
  if (const std::string e = folder.open(opt.out_dir); !e.empty()) {
    fmt::print(err, "greenwave: --out {}: {}\n", opt.out_dir, e);
    return 2;
  }
  RunOptions staged = opt;
  staged.out_dir = folder.path();
  b.out_dir = folder.path();
  b.host.plant = plant_factory(staged, s);
  {
    // A summary that says "not complete" from the start: if the host itself dies (SIGKILL,
    // OOM) before the end, this is what its staging folder shows.
    RunResult pending;
    pending.scenario = s.name;
    pending.controller = "Eco-CACC (DP leaders, PID-CACC followers)";
    pending.transport = opt.bus;
    pending.route_length_m = s.route.length_m;
    pending.lights = s.lights;
    pending.complete = false;
    pending.incomplete_reason = "the run is in progress, or its host process was killed before writing the results";
    try {
      write_summary_json(pending, folder.path() + "/summary.json");
    } catch (const std::exception& e) {
      fmt::print(err, "greenwave: {}\n", e.what());
      folder.discard();
      return 1;
    }
  }
  if (injector)
    fmt::print(out, "faults: {} (seed {})\nreplay: {}\n", to_text(injector->spec()), opt.seed, replay_command(opt, injector->spec()));
  BusRunOutcome o = run_bus(s, b);
  if (injector) {
    o.faults = {{"spec", to_text(injector->spec())}, {"seed", opt.seed}, {"replay", replay_command(opt, injector->spec())},
                {"injected", to_json(injector->counts())}};
    if (const auto& c = injector->spec().spat_change; c.active()) {
      auto lights = nlohmann::json::array();
      for (std::size_t j = 0; j < s.lights.size(); ++j) {
        if (!c.applies_to(j)) continue;
        const auto a = changed_timing(s.lights[j], c, j);
        auto t = [](const gw::model::SignalTiming& x) {
          return nlohmann::json{{"green_s", x.green_s}, {"red_s", x.red_s}, {"offset_s", x.offset_s}};
        };
        lights.push_back({{"light", j + 1}, {"position_m", a.position_m}, {"before", t(s.lights[j])}, {"after", t(a)}});
      }
      o.faults["spat_change"] = {{"t_s", c.t_s}, {"lights", lights}};
    }
    const auto& c = injector->counts();
    fmt::print(out,
               "faults injected: host->ECU {} corrupted, {} dropped, {} duplicated, {} delayed; ECU->host {} corrupted, "
               "{} dropped, {} duplicated, {} delayed; {} silenced, {} babble, V2V {} burst-lost {} reordered {} stale, "
               "SPaT {} lost, radar {} dropouts, {} restarts, {} stalls\n",
               c.corrupted(0), c.dropped[0], c.duplicated[0], c.delayed[0], c.corrupted(1), c.dropped[1], c.duplicated[1],
               c.delayed[1], c.silenced, c.babble_frames, c.v2v_burst_lost, c.v2v_reordered, c.v2v_stale, c.spat_lost,
               c.radar_dropouts, c.restarts, c.stalls);
    fmt::print(out, "E2E rejected: by the ECUs {} (must: >= {}), by the host {} (must: >= {})\n",
               o.ecu_e2e_known ? std::to_string(o.ecu_e2e_bad_crc + o.ecu_e2e_bad_sequence) : std::string("unknown"),
               c.e2e_must_reject(0), o.host.host_e2e_bad_crc + o.host.host_e2e_bad_sequence, c.e2e_must_reject(1));
  }
  if (o.exit_code == 2) {
    folder.discard();
    fmt::print(err, "greenwave: {}\n", o.error);
    return 2;
  }
  const bool ran = o.host.hold_ticks > 0 || o.host.run_ticks > 0;
  std::string write_error;
  if (ran) {
    o.host.result.complete = o.exit_code == 0;
    o.host.result.incomplete_reason = o.error;
    write_error = write_results(o.host.result, folder.path());
    if (write_error.empty()) {
      try {
        write_bus_report(o, b, folder.path() + "/bus_report.json");
      } catch (const std::exception& e) {
        write_error = e.what();
      }
    }
  }
  if (o.exit_code != 0) {
    fmt::print(err, "greenwave: run failed: {}\n", o.error);
    if (!write_error.empty()) fmt::print(err, "greenwave: {}\n", write_error);
    return keep_failed_run(folder,
                       ran && write_error.empty()
                           ? fmt::format("results up to t = {:.2f} s (summary.json \"complete\": false) and the candump "
                                         "traces are",
                                         o.host.result.simulated_s)
                           : std::string("what the run wrote (summary.json \"complete\": false, the ECUs' output) is"),
                       err);
  }
  if (!write_error.empty()) {
    fmt::print(err, "greenwave: the run completed but its results could not be written: {}\n", write_error);
    return keep_failed_run(folder, "what was written is", err);
  }
  if (const std::string e = folder.commit(); !e.empty()) {
    fmt::print(err, "greenwave: the run completed but its results could not be moved into place: {}\n", e);
    return 1;
  }
  for (const auto& v : o.host.result.vehicles) fmt::print(out, "{}\n", v.decision);
  print_summary(o.host.result, out);
  if (opt.plant != "builtin") fmt::print(out, "SUMO collision reports (vehicles colliding, summed over steps): {}\n", o.host.result.plant_collisions);
  for (const auto& line : o.host.result.plant_report) fmt::print(out, "{}\n", line);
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

std::string unstable_gains(const Scenario& s) {
  for (const auto& cls : s.classes) {
    if (std::find(s.platoon.begin(), s.platoon.end(), &cls - s.classes.data()) == s.platoon.end()) continue;
    const auto& g = s.cacc.gains;
    const StabilityReport rep = analyse_stability(g, s.cacc.headway_s, cls.params.driveline_lag_s, 0.0);
    if (!rep.internally_stable)
      return fmt::format("{}: cacc gains kp = {}, kd = {}, ka = {} are not internally stable for vehicle class '{}' "
                         "(headway {} s, driveline lag {} s: slowest pole {:.3g}{:+.3g}i); see greenwave stability "
                         "--gains custom --kp {} --kd {} --ka {} --headway {} --lag {}, or run anyway with "
                         "--allow-unstable",
                         s.source_path, g.kp, g.kd, g.ka, cls.name, s.cacc.headway_s, cls.params.driveline_lag_s,
                         rep.dominant.s.real(), rep.dominant.s.imag(), g.kp, g.kd, g.ka, s.cacc.headway_s,
                         cls.params.driveline_lag_s);
  }
  return {};
}

std::string validate_run_options(const RunOptions& o) {
  if (o.controller != "eco-cacc" && o.controller != "baseline")
    return fmt::format("--controller must be eco-cacc or baseline, not '{}'", o.controller);
  std::string scheme = o.bus, name;
  if (const auto c = o.bus.find(':'); c != std::string::npos) {
    scheme = o.bus.substr(0, c);
    name = o.bus.substr(c + 1);
  }
  if (scheme != "direct" && scheme != "ubus" && scheme != "inproc" && scheme != "socketcan")
    return fmt::format("--bus must be ubus, ubus:NAME, inproc, socketcan:<prefix> or direct, not '{}'", o.bus);
  if ((scheme == "direct" || scheme == "inproc") && o.bus.find(':') != std::string::npos)
    return fmt::format("--bus {}: {} takes no name", o.bus, scheme);
  if (scheme == "ubus" && o.bus.find(':') != std::string::npos && name.empty())
    return "--bus ubus: the name after the colon is empty; give ubus:NAME (channels NAME01..NAMENN) or plain ubus "
           "(this run's own gw<pid>-NN)";
  if (o.controller == "baseline" && given(o, "--bus") && scheme != "direct")
    return fmt::format("--controller baseline runs without frames: --bus {} does not apply (omit it or use direct)", o.bus);
  const bool frames = o.controller == "eco-cacc" && scheme != "direct";
  if (!frames) {
    if (!o.faults.empty())
      return fmt::format("--faults acts on the frames of a bus run; it does not apply to {}",
                         o.controller == "baseline" ? "--controller baseline" : "--bus direct");
    if (const char* opt = first_given(o, kBusOptions))
      return fmt::format("{} applies only to a run on a bus (ubus, inproc, socketcan), not to {}", opt,
                         o.controller == "baseline" ? "--controller baseline" : "--bus direct");
  }
  if (scheme == "inproc")
    if (const char* opt = first_given(o, {"--attach", "--attach-timeout-s", "--ecu-binary", "--ecu-traces"}))
      return fmt::format("{} does not apply to --bus inproc (the ECUs run inside this process)", opt);
  if (o.attach && given(o, "--ecu-binary")) return "--ecu-binary does not apply with --attach (no ECU is started)";
  if (o.attach && given(o, "--ecu-traces")) return "--ecu-traces does not apply with --attach (no ECU is started)";
  if (scheme == "socketcan" && o.attach && given(o, "--attach-timeout-s"))
    return "--attach-timeout-s does not apply to --bus socketcan with --attach (the host cannot see who is on an "
           "interface; an absent ECU shows as a late first tick)";
  if (o.clock != "lockstep" && o.clock != "realtime")
    return fmt::format("--clock must be lockstep or realtime, not '{}'", o.clock);
  if (o.clock == "realtime" && given(o, "--tick-timeout-s"))
    return "--tick-timeout-s applies only to --clock lockstep";
  if (!std::isfinite(o.v2v_loss) || o.v2v_loss < 0.0 || o.v2v_loss > 1.0)
    return fmt::format("--v2v-loss must be a probability in [0, 1], not {}", o.v2v_loss);
  if (!std::isfinite(o.v2v_latency_ms) || o.v2v_latency_ms < 0.0 || !std::isfinite(o.v2v_jitter_ms) ||
      o.v2v_jitter_ms < 0.0)
    return "--v2v-latency-ms and --v2v-jitter-ms must be finite and >= 0";
  if (given(o, "--seed") && o.v2v_loss == 0.0 && o.v2v_jitter_ms == 0.0 && o.faults.empty())
    return "--seed seeds the V2V loss and jitter draws and the --faults: it needs --v2v-loss, --v2v-jitter-ms or --faults";
  if (!o.v2v_outage.empty()) {
    double a = 0.0, b = 0.0;
    if (!parse_pair(o.v2v_outage, a, b) || !std::isfinite(a) || !std::isfinite(b) || a < 0.0 || b <= a)
      return fmt::format("--v2v-outage expects <start_s>:<end_s> with 0 <= start < end, not '{}'", o.v2v_outage);
  }
  if (!o.delay_sync.empty()) {
    const auto c = o.delay_sync.find(':');
    long tick = 0;
    double tick_d = 0.0, ms = 0.0;
    if (c == std::string::npos || !parse_unsigned(o.delay_sync.substr(0, c), tick) ||
        !parse_pair(o.delay_sync, tick_d, ms) || !std::isfinite(ms) || ms <= 0.0)
      return fmt::format("--delay-sync expects <tick>:<ms> (tick an integer >= 0, ms > 0), not '{}'", o.delay_sync);
  }
  if (!std::isfinite(o.attach_timeout_s) || o.attach_timeout_s <= 0.0) return "--attach-timeout-s must be > 0";
  if (!std::isfinite(o.tick_timeout_s) || o.tick_timeout_s <= 0.0) return "--tick-timeout-s must be > 0";
  for (const auto& [flag, v] : {std::pair{"--attach-timeout-s", o.attach_timeout_s}, std::pair{"--tick-timeout-s", o.tick_timeout_s}})
    if (v > kMaxWaitS)
      return fmt::format("{} {}: at most {:.0f} s (a day): a wait that long is a hang, not a timeout", flag, v, kMaxWaitS);
  if (o.progress < -1 || o.progress > 1) return "--progress must be -1 (auto), 0 or 1";
  return validate_plant_options(o);
}

std::string validate_run_for_scenario(const RunOptions& o, const Scenario& s) {
  // The host runs ceil(t_max / control period) run ticks at most (HostSimulator::run).
  const double tick_s = s.rates.control_period_s;
  const long ticks = static_cast<long>(std::ceil(s.route.t_max_s / tick_s));
  const double run_ms = s.route.t_max_s * 1000.0;
  const std::string run = fmt::format("route.t_max_s = {} s of {}", s.route.t_max_s, s.source_path);
  if (!o.delay_sync.empty()) {
    long tick = 0;
    double tick_d = 0.0, ms = 0.0;
    (void)parse_unsigned(o.delay_sync.substr(0, o.delay_sync.find(':')), tick);
    (void)parse_pair(o.delay_sync, tick_d, ms);
    if (tick >= ticks)
      return fmt::format("--delay-sync {}: tick {} is past the run's last tick, {} (the run has at most {} ticks of {} ms: "
                         "{})",
                         o.delay_sync, tick, ticks - 1, ticks, tick_s * 1000.0, run);
    if (ms > run_ms)
      return fmt::format("--delay-sync {}: a hold of {} ms is longer than the whole run ({} ms: {})", o.delay_sync, ms,
                         run_ms, run);
  }
  if (o.v2v_latency_ms + o.v2v_jitter_ms > run_ms)
    return fmt::format("{} {} ms: a beacon delayed longer than the whole run ({} ms: {}) is never delivered; give at "
                       "most {} ms (--v2v-loss 1 loses every beacon)",
                       o.v2v_jitter_ms > 0.0 ? "--v2v-latency-ms + --v2v-jitter-ms =" : "--v2v-latency-ms",
                       o.v2v_latency_ms + o.v2v_jitter_ms, run_ms, run, run_ms);
  if (!o.v2v_outage.empty()) {
    double a = 0.0, b = 0.0;
    (void)parse_pair(o.v2v_outage, a, b);
    if (a >= s.route.t_max_s)
      return fmt::format("--v2v-outage {}: starts at or after the end of the run ({}), so no beacon would be lost",
                         o.v2v_outage, run);
  }
  return {};
}

int run_command(const RunOptions& opt, std::ostream& out, std::ostream& err) {
  Scenario s;
  try {
    s = load_scenario(opt.scenario);
  } catch (const ScenarioError& e) {
    fmt::print(err, "greenwave: scenario error: {}\n", e.what());
    return 2;
  }
  if (const std::string e = validate_run_options(opt); !e.empty()) {
    fmt::print(err, "greenwave: {}\n", e);
    return 2;
  }
  if (opt.controller == "eco-cacc" && !opt.allow_unstable)
    if (const std::string e = unstable_gains(s); !e.empty()) {
      fmt::print(err, "greenwave: {}\n", e);
      return 2;
    }
  if (!opt.faults.empty() && (opt.controller == "baseline" || opt.bus == "direct")) {
    fmt::print(err, "greenwave: --faults acts on the frames of a bus run; it does not apply to {}\n",
               opt.controller == "baseline" ? "--controller baseline" : "--bus direct");
    return 2;
  }
  if (opt.controller == "baseline" || opt.bus == "direct")
    if (const std::string e = bus_section_refusal(s, opt.controller == "baseline" ? "--controller baseline" : "--bus direct");
        !e.empty()) {
      fmt::print(err, "greenwave: {}\n", e);
      return 2;
    }
  if (const std::string e = validate_traffic(opt, s); !e.empty()) {
    fmt::print(err, "greenwave: {}\n", e);
    return 2;
  }
  if (const std::string e = validate_run_for_scenario(opt, s); !e.empty()) {
    fmt::print(err, "greenwave: {}\n", e);
    return 2;
  }
  if (const std::string e = check_out_dir(opt.out_dir); !e.empty()) {
    fmt::print(err, "greenwave: {}\n", e);
    return 2;
  }
  EcuTarget target;
  if (!opt.ecu_target.empty())
    if (const std::string e = check_ecu_target(opt, s, target); !e.empty()) {
      fmt::print(err, "greenwave: {}\n", e);
      return 2;
    }
  if (opt.plant != "builtin") fmt::print(out, "plant: {}{}\n", opt.plant, opt.sumo_gui ? " (sumo-gui)" : "");
  if (opt.controller != "baseline" && opt.bus != "direct") return run_on_bus(opt, s, target, out, err);
  // Without a bus the run is computed in memory and written at the end: the staging folder is
  // created then, or from the start when SUMO works in it (<out>/sumo).
  StagedFolder folder;
  RunOptions staged = opt;
  auto open_folder = [&] {
    if (const std::string e = folder.open(opt.out_dir); !e.empty()) {
      fmt::print(err, "greenwave: --out {}: {}\n", opt.out_dir, e);
      return false;
    }
    staged.out_dir = folder.path();
    return true;
  };
  if (opt.plant != "builtin" && !open_folder()) return 2;
  RunResult r;
  if (opt.controller == "baseline") {
    r = run_baseline(s, s.route.t_max_s);
    r.transport = "direct";
  } else {
    try {
      const auto plant = plant_factory(staged, s);
      r = run_platoon(s, plant ? plant() : nullptr);
    } catch (const SumoError& e) {
      fmt::print(err, "greenwave: {}\n", e.what());
      return drop_or_keep(folder, err);
    } catch (const std::runtime_error& e) {
      fmt::print(err, "greenwave: run failed: {}\n", e.what());
      return drop_or_keep(folder, err);
    }
    r.transport = "direct";
    for (const auto& v : r.vehicles) fmt::print(out, "{}\n", v.decision);
  }
  if (folder.path().empty() && !open_folder()) return 2;
  if (const std::string e = write_results(r, folder.path()); !e.empty()) {
    fmt::print(err, "greenwave: the run completed but its results could not be written: {}\n", e);
    return keep_failed_run(folder, "what was written is", err);
  }
  if (const std::string e = folder.commit(); !e.empty()) {
    fmt::print(err, "greenwave: the run completed but its results could not be moved into place: {}\n", e);
    return 1;
  }
  print_summary(r, out);
  if (opt.plant != "builtin") fmt::print(out, "SUMO collision reports (vehicles colliding, summed over steps): {}\n", r.plant_collisions);
  for (const auto& line : r.plant_report) fmt::print(out, "{}\n", line);
  fmt::print(out, "results: {}/summary.json, summary.txt, timeseries/\n", opt.out_dir);
  return plot(opt, err);
}

}  // namespace gw::sim

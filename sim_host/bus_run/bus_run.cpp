#include "sim_host/bus_run/bus_run.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "firmware/ecu_node/ecu_node.hpp"
#include "hal/factory/can_port_factory.hpp"
#include "hal/posix/posix_clock.hpp"
#include "hal/ringbus/ubus.hpp"
#include "sim_host/ecu_main/ecu_stats_json.hpp"
#include "sim_host/host_sim/ecu_processes.hpp"
#include "sim_host/host_sim/host_result.hpp"
#include "sim_host/host_sim/host_simulator.hpp"
#include "sim_host/host_sim/progress_line.hpp"
#include "sim_host/results/histogram_json.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/runner/platoon_run.hpp"

namespace gw::sim {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop.store(true); }

// SIGINT/SIGTERM end the run cleanly (results and traces so far are written) for as long as
// this guard lives; the previous handlers come back afterwards.
class StopSignals {
 public:
  StopSignals() {
    g_stop.store(false);
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

// Per-vehicle file names inside the results folder (can/, ecu/): gwNN whatever the bus.
std::string channel_name(int k) { return fmt::format("gw{:02}", k); }

// The ubus channels of one run: <namespace><NN>, and a lock file held for the whole run so a
// second run on the same names is refused instead of mixed in. At exit the channels and the
// lock go (a run killed with SIGKILL leaves them; the next run finds the lock free and the
// channels unused, so it initialises them again — hal/ringbus/ubus.hpp).
class UbusNamespace {
 public:
  ~UbusNamespace() {
    if (fd_ < 0) return;
    for (const auto& c : channels_) hal::ubus_remove(c);
    ::unlink(lock_path_.c_str());
    ::close(fd_);
  }
  // "" on success, else why the namespace cannot be used.
  std::string claim(const std::string& ns, int n) {
    for (int k = 1; k <= n; ++k) channels_.push_back(fmt::format("{}{:02}", ns, k));
    lock_path_ = hal::ubus_path(ns + "lock");
    if (lock_path_.empty() || hal::ubus_path(channels_.back()).empty())
      return fmt::format("--bus ubus:{}: invalid channel namespace (letters, digits, _ - ., at most 60)", ns);
    fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0600);
    if (fd_ < 0)
      return fmt::format("ubus namespace '{}': cannot open its lock {}: {}", ns, lock_path_, std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char pid[32] = {};
      const ssize_t got = ::pread(fd_, pid, sizeof pid - 1, 0);
      ::close(fd_);
      fd_ = -1;
      channels_.clear();
      return fmt::format("ubus namespace '{}' (channels {}01..{}{:02}) is in use by a live run{}; choose another "
                         "with --bus ubus:NAME",
                         ns, ns, ns, n, got > 0 ? fmt::format(" (pid {})", std::string(pid, static_cast<std::size_t>(got))) : "");
    }
    const std::string me = std::to_string(::getpid());
    if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size()))
      return fmt::format("ubus namespace '{}': cannot write its lock {}: {}", ns, lock_path_, std::strerror(errno));
    return {};
  }
  const std::string& channel(int k) const { return channels_[static_cast<std::size_t>(k - 1)]; }

 private:
  int fd_ = -1;
  std::string lock_path_;
  std::vector<std::string> channels_;
};

// Receivers registered on a SocketCAN interface (raw and can-isotp sockets), from the
// kernel's receive lists /proc/net/can/rcvlist_{all,fil,inv,sff,eff,err}; -1 if unreadable.
long socketcan_receivers(const std::string& ifname) {
  long count = 0;
  bool any = false;
  for (const char* list : {"all", "fil", "inv", "sff", "eff", "err"}) {
    std::ifstream in(fmt::format("/proc/net/can/rcvlist_{}", list));
    if (!in) continue;
    any = true;
    std::string tok;
    while (in >> tok) count += tok == ifname ? 1 : 0;
  }
  return any ? count : -1;
}

// [bus] plan_transfer = "fd" on SocketCAN: every interface must carry CAN FD frames (MTU 72,
// CANFD_MTU: `ip link set vcanN mtu 72`); empty string when it does.
std::string socketcan_fd_missing(const std::string& ifname) {
  std::ifstream in(fmt::format("/sys/class/net/{}/mtu", ifname));
  long mtu = 0;
  if (!(in >> mtu)) return fmt::format("{}: no such network interface (cannot read its MTU)", ifname);
  if (mtu != 72)
    return fmt::format("the scenario's [bus] plan_transfer = \"fd\" needs CAN FD interfaces, but {} has MTU {} "
                       "(classic CAN); make it FD-capable with `ip link set {} mtu 72`, or use plan_transfer = \"classic\"",
                       ifname, mtu, ifname);
  return {};
}

std::string probe_socketcan() {
  const int fd = ::socket(AF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  if (fd >= 0) {
    ::close(fd);
    return {};
  }
  return fmt::format(
      "SocketCAN is not available on this kernel: socket(AF_CAN, SOCK_RAW, CAN_RAW) failed: {} "
      "(the kernel lacks CONFIG_CAN / the can-raw module); use --bus ubus, the user-space bus",
      std::strerror(errno));
}

gw::fw::EcuNodeOptions node_options(const Scenario& s, bool deterministic) {
  gw::fw::EcuNodeOptions o;
  o.measured_fields_on_bus = !deterministic;
  o.plan_fd = s.plan_fd;  // [bus] plan_transfer
  o.beacon_every_ticks = static_cast<int>(std::max(1L, std::lround(1.0 / (s.rates.v2v_hz * s.rates.control_period_s))));
  return o;
}

BusRunOutcome failed(BusRunOutcome r, int code, std::string msg) {
  r.exit_code = code;
  r.error = std::move(msg);
  return r;
}

}  // namespace

BusRunOutcome run_bus(const Scenario& s, const BusRunOptions& o) {
  BusRunOutcome r;
  const int n = static_cast<int>(s.platoon.size());
  std::string scheme = o.bus, prefix;
  if (const auto c = o.bus.find(':'); c != std::string::npos) {
    scheme = o.bus.substr(0, c);
    prefix = o.bus.substr(c + 1);
  }
  r.transport = o.bus;
  if (scheme != "ubus" && scheme != "inproc" && scheme != "socketcan")
    return failed(r, 2, fmt::format("unknown bus '{}' (expected ubus, inproc or socketcan:<prefix>)", o.bus));
  if (scheme == "socketcan") {
    if (prefix.empty()) return failed(r, 2, "--bus socketcan:<prefix> needs an interface prefix (e.g. socketcan:vcan)");
    if (auto e = probe_socketcan(); !e.empty()) return failed(r, 1, e);
    if (s.plan_fd)
      for (int k = 1; k <= n; ++k)
        if (auto e = socketcan_fd_missing(fmt::format("{}{}", prefix, k)); !e.empty()) return failed(r, 2, e);
  }
  if (scheme == "inproc" && o.attach) return failed(r, 2, "--attach needs a shared bus (ubus or socketcan)");
  if (scheme == "inproc" && !prefix.empty()) return failed(r, 2, fmt::format("--bus {}: inproc takes no name", o.bus));

  // ubus channel names: --bus ubus:NAME gives NAME01..NAMENN; plain ubus gives this run's
  // own gw<pid>-01.. (spawned) or gw01.. (attached: the names the HIL ECUs are told).
  UbusNamespace ubus_ns;
  if (scheme == "ubus") {
    const std::string ns = !prefix.empty() ? prefix : o.attach ? std::string("gw") : fmt::format("gw{}-", ::getpid());
    if (auto e = ubus_ns.claim(ns, n); !e.empty()) return failed(r, 2, e);
  }
  auto bus_channel = [&](int k) { return scheme == "ubus" ? ubus_ns.channel(k) : channel_name(k); };

  const bool spawn = scheme != "inproc" && !o.attach;
  std::string ecu_binary = o.ecu_binary.empty() ? default_ecu_binary() : o.ecu_binary;
  if (spawn && (ecu_binary.empty() || ::access(ecu_binary.c_str(), X_OK) != 0))
    return failed(r, 2, fmt::format("cannot find the ECU executable{}{} (use --ecu-binary <path>)",
                                    ecu_binary.empty() ? "" : " ", ecu_binary));

  HostConfig cfg = o.host;
  cfg.trace_dir = o.traces ? o.out_dir + "/can" : std::string();
  if (o.traces) std::filesystem::create_directories(cfg.trace_dir);
  if (spawn) std::filesystem::create_directories(o.out_dir + "/ecu");

  // Host ports (and, for ubus spawned runs, fresh channels: an old ring of a previous run would
  // still count its nodes).
  std::vector<std::unique_ptr<hal::CanPort>> host_ports, ecu_ports;
  std::vector<std::string> uris;
  for (int k = 1; k <= n; ++k) {
    const std::string ch = bus_channel(k);
    std::string uri = scheme == "socketcan" ? fmt::format("socketcan:{}{}", prefix, k) : fmt::format("{}:{}", scheme, ch);
    if (scheme == "ubus" && spawn) hal::ubus_remove(ch);
    std::string err;
    auto port = hal::open_can_port(uri, err);
    if (!port) return failed(r, 1, fmt::format("cannot open channel {}: {}", uri, err));
    host_ports.push_back(std::move(port));
    if (scheme == "inproc") {
      auto ep = hal::open_can_port(uri, err);
      if (!ep) return failed(r, 1, fmt::format("cannot open channel {}: {}", uri, err));
      ecu_ports.push_back(std::move(ep));
    }
    uris.push_back(uri);
  }

  StopSignals signals;
  cfg.stop_flag = &g_stop;
  EcuProcesses procs;
  // In-process ECUs: one EcuNode per vehicle (each holds its DP workspace, ~5 MB, on the heap),
  // each on its own clock over its channel.
  std::vector<std::unique_ptr<EcuClock>> clocks;
  std::vector<std::unique_ptr<gw::fw::EcuNode>> nodes;
  HostHooks hooks;
  std::vector<long> rx_before;  // socketcan, spawned: receivers per interface before the ECUs started
  std::vector<std::vector<std::string>> node_args;  // spawned: each node's command line, for a restart
  std::vector<int> restarts_of(static_cast<std::size_t>(n), 0);
  if (scheme == "inproc") {
    const auto opt = node_options(s, o.deterministic);
    for (int i = 0; i < n; ++i) {
      clocks.push_back(std::make_unique<EcuClock>(cfg.clock, *ecu_ports[static_cast<std::size_t>(i)]));
      nodes.push_back(std::make_unique<gw::fw::EcuNode>());
      auto o_i = opt;
      o_i.secoc = secoc_provision(s.secoc_keys, s.secoc, i);
      nodes.back()->init(make_ecu_calibration(s, i), clocks.back()->port(), clocks.back()->clock(), o_i);
    }
    // A power cycle: the node's RAM is lost (trajectory cache included) and a fresh image
    // starts from init() on its channel.
    hooks.restart_node = [&, opt](int node) {
      auto& slot = nodes[static_cast<std::size_t>(node - 1)];
      r.ecu_e2e_bad_crc += slot->decoder().drops(gw::fw::DropReason::bad_crc);
      r.ecu_e2e_bad_sequence += slot->decoder().drops(gw::fw::DropReason::bad_sequence);
      auto& clock = clocks[static_cast<std::size_t>(node - 1)];
      clock = std::make_unique<EcuClock>(cfg.clock, *ecu_ports[static_cast<std::size_t>(node - 1)]);
      slot = std::make_unique<gw::fw::EcuNode>();
      auto o_i = opt;
      o_i.secoc = secoc_provision(s.secoc_keys, s.secoc, node - 1);
      slot->init(make_ecu_calibration(s, node - 1), clock->port(), clock->clock(), o_i);
    };
    if (cfg.clock == ClockMode::lockstep) {
      hooks.after_send = [&nodes] {
        for (auto& nd : nodes) nd->service();
      };
    } else {
      // Real time in one process: each node's release follows the host's tick.
      hooks.after_send = [&nodes, &clocks] {
        for (std::size_t i = 0; i < nodes.size(); ++i) nodes[i]->service_release(clocks[i]->release_now());
      };
    }
  } else if (spawn) {
    if (scheme == "socketcan")
      for (int k = 1; k <= n; ++k) rx_before.push_back(socketcan_receivers(fmt::format("{}{}", prefix, k)));
    node_args.resize(static_cast<std::size_t>(n));
    for (int k = 1; k <= n; ++k) {
      std::vector<std::string> args{"--scenario", o.scenario_arg, "--node", std::to_string(k), "--bus",
                                    uris[static_cast<std::size_t>(k - 1)], "--clock", to_string(cfg.clock)};
      if (o.deterministic) args.push_back("--deterministic");
      args.push_back("--stats-json");
      args.push_back(fmt::format("{}/ecu/{}.json", o.out_dir, channel_name(k)));
      if (o.ecu_traces) {
        args.push_back("--trace");
        args.push_back(fmt::format("{}/ecu/{}.log", o.out_dir, channel_name(k)));
      }
      std::string err;
      if (!procs.spawn(k, ecu_binary, args, fmt::format("{}/ecu/{}.out", o.out_dir, channel_name(k)), err))
        return failed(r, 1, err);
      node_args[static_cast<std::size_t>(k - 1)] = std::move(args);
    }
    hooks.check_nodes = [&procs] { return procs.poll_exited(); };
    hooks.pause_node = [&procs](int node, bool stop) { (void)procs.pause(node, stop); };
    // A power cycle of an ECU process: SIGKILL, and the same node started again (its output
    // goes to ecu/gwNN.restartK.out). In lockstep the host waits until the new process has
    // joined its channel, so it sees the next SimSync; in real time the platoon drives on and
    // the node is back when it is (HostSimulator gives it kRestartGraceS).
    hooks.restart_node = [&, ecu_binary](int node) {
      const auto i = static_cast<std::size_t>(node - 1);
      ++restarts_of[i];
      const long joined_before = scheme == "ubus" ? hal::ubus_ports_opened(bus_channel(node)) : -1;
      std::string err;
      if (!procs.respawn(node, ecu_binary, node_args[i],
                         fmt::format("{}/ecu/{}.restart{}.out", o.out_dir, channel_name(node), restarts_of[i]), err)) {
        fmt::print(stderr, "greenwave: {}\n", err);  // the host then reports the node dead
        return;
      }
      if (cfg.clock != ClockMode::lockstep || joined_before < 0) return;
      const auto t0 = std::chrono::steady_clock::now();
      while (hal::ubus_ports_opened(bus_channel(node)) <= joined_before &&
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < o.attach_timeout_s) {
        const timespec step{0, 1'000'000};
        nanosleep(&step, nullptr);
      }
    };
  }
  // Wait for every ECU to join its channel before the first frame is sent (a node that joins
  // later would never see the first SimSync), up to attach_timeout_s. ubus: the ring counts
  // the ports ever opened on it, 1 for the host's own and 2 once the ECU has joined (from then
  // on the ECU receives everything the host publishes, so nothing needs to be re-sent and
  // traces stay deterministic); attached (HIL) ECUs may start before or after this host.
  // SocketCAN, spawned: each interface has a receiver more than before our ECUs started (the
  // kernel's receive lists). SocketCAN, attached: the host cannot tell who is on an
  // interface, so an absent ECU shows as a late first tick, named by node.
  std::function<bool(int)> joined;
  if (scheme == "ubus") joined = [&](int k) { return hal::ubus_ports_opened(bus_channel(k)) >= 2; };
  if (scheme == "socketcan" && spawn && !rx_before.empty() && rx_before.front() >= 0)
    joined = [&](int k) {
      return socketcan_receivers(fmt::format("{}{}", prefix, k)) > rx_before[static_cast<std::size_t>(k - 1)];
    };
  if (joined) {
    if (o.attach && scheme == "ubus") {
      const std::string first = bus_channel(1);
      std::printf("attach: waiting up to %.0f s for the ECUs on ubus:%s..%s (greenwave-ecu --scenario %s --node K "
                  "--bus ubus:%sKK --clock %s)\n",
                  o.attach_timeout_s, first.c_str(), bus_channel(n).c_str(), o.scenario_arg.c_str(),
                  first.substr(0, first.size() - 2).c_str(), to_string(cfg.clock));
      std::fflush(stdout);
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 1; k <= n; ++k) {
      while (!joined(k)) {
        if (auto dead = procs.poll_exited(); !dead.empty())
          return failed(r, 1, fmt::format("ECU node {} {} before joining its channel", dead.front().node,
                                          dead.front().why));
        if (g_stop.load()) return failed(r, 1, "interrupted while waiting for the ECUs to attach");
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > o.attach_timeout_s)
          return failed(r, 1, fmt::format("ECU node {} did not join channel {} within {:.0f} s", k,
                                          uris[static_cast<std::size_t>(k - 1)], o.attach_timeout_s));
        const timespec step{0, 2'000'000};
        nanosleep(&step, nullptr);
      }
    }
  }
  ProgressLine line(stderr, o.progress, [&] {
    std::vector<double> p;
    for (const auto& l : s.lights) p.push_back(l.position_m);
    return p;
  }());
  if (o.progress) hooks.progress = [&line](const Progress& p) { line.update(p); };

  std::vector<pid_t> ecu_pids;
  for (const auto& p : procs.processes()) ecu_pids.push_back(p.pid);
  RunPhaseMeter meter(o.heap_probe, std::move(ecu_pids));
  hooks.run_phase = [&meter](bool running) { running ? meter.begin() : meter.end(); };
  std::unique_ptr<HostSimulator> host;
  try {
    host = std::make_unique<HostSimulator>(s, cfg, std::move(host_ports), hooks);
  } catch (const std::exception& e) {  // a trace file that cannot be created
    return failed(r, 1, e.what());
  }
  try {
    r.host = host->run();
  } catch (const std::exception& e) {  // the plant failed mid-run (a SUMO server gone)
    return failed(r, 1, e.what());
  }
  r.run_phase = meter.report(r.host.run_ticks);
  line.finish();
  r.host.result.transport = scheme == "socketcan" ? o.bus : scheme;
  if (spawn) procs.reap_all(5.0);
  // Each ECU's own statistics and its role decision with the numbers behind it (the in-process
  // run's describe_decision text): in-process nodes are asked directly, spawned processes wrote
  // both at exit (--stats-json). Attached ECUs: nothing to ask, the host's EcuStatus reading stays.
  r.ecu_timing.assign(static_cast<std::size_t>(n), nlohmann::json());
  auto& vehicles = r.host.result.vehicles;
  for (std::size_t k = 0; k < static_cast<std::size_t>(n); ++k) {
    auto& t = r.ecu_timing[k];
    std::string decision;
    if (scheme == "inproc") {
      t = ecu_stats_json(*nodes[k], 0);
      if (nodes[k]->ready()) decision = describe_decision(s, static_cast<int>(k), nodes[k]->app());
    } else if (spawn) {
      std::ifstream in(fmt::format("{}/ecu/{}.json", o.out_dir, channel_name(static_cast<int>(k) + 1)));
      if (in) t = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
      if (t.is_discarded()) t = nlohmann::json();  // a killed ECU wrote none, or half of one
      if (t.is_object() && t.contains("decision")) {
        decision = t["decision"].get<std::string>();
        t.erase("decision");  // it goes to summary.json, with the vehicle
      }
    }
    if (k < vehicles.size()) vehicles[k].decision = with_ecu_decision(decision, vehicles[k].decision);
  }
  r.ecu_e2e_known = true;
  for (const auto& t : r.ecu_timing) {
    if (!t.is_object() || !t.contains("counters") || !t["counters"].contains("rx_drops_by_reason")) {
      r.ecu_e2e_known = false;
      continue;
    }
    const auto& d = t["counters"]["rx_drops_by_reason"];
    r.ecu_e2e_bad_crc += d.value("bad_crc", std::uint64_t{0});
    r.ecu_e2e_bad_sequence += d.value("bad_sequence", std::uint64_t{0});
    if (t.contains("secoc"))
      for (const char* k : {"mac_fail_spat", "mac_fail_beacon", "replay_spat", "replay_beacon", "unpaired", "malformed"})
        r.ecu_secoc_rejected += t["secoc"].value(k, std::uint64_t{0});
  }
  if (!r.host.ok) {
    r.exit_code = 1;
    r.error = r.host.error;
  }
  return r;
}

void write_bus_report(const BusRunOutcome& r, const BusRunOptions& o, const std::string& path) {
  const auto& h = r.host;
  nlohmann::json j;
  j["transport"] = r.transport;
  j["clock"] = to_string(o.host.clock);
  j["ok"] = r.exit_code == 0;
  j["error"] = r.error;
  auto& fs = j["failed_nodes"] = nlohmann::json::array();
  for (const auto& f : h.failures) fs.push_back({{"node", f.node}, {"why", f.why}});
  j["hold_ticks"] = h.hold_ticks;
  j["run_ticks"] = h.run_ticks;
  j["simulated_s"] = h.result.simulated_s;
  j["wall_s"] = h.wall_s;
  j["planning_wall_s"] = h.planning_wall_s;
  const double run_wall = h.wall_s - h.planning_wall_s;
  j["real_time_factor"] = run_wall > 0.0 ? h.result.simulated_s / run_wall : 0.0;
  j["v2v"] = {{"latency_s", o.host.v2v.latency_s}, {"jitter_s", o.host.v2v.jitter_s}, {"loss", o.host.v2v.loss},
              {"seed", o.host.v2v.seed}, {"sent", h.v2v_sent}, {"lost", h.v2v_lost}, {"delivered", h.v2v_delivered}};
  j["isotp_frames_relayed"] = h.isotp_relayed;
  j["host_rx_drops"] = h.host_rx_drops;
  j["e2e_rejected"] = {{"by_host", {{"bad_crc", h.host_e2e_bad_crc}, {"bad_sequence", h.host_e2e_bad_sequence}}},
                       {"by_ecus", r.ecu_e2e_known ? nlohmann::json{{"bad_crc", r.ecu_e2e_bad_crc},
                                                                    {"bad_sequence", r.ecu_e2e_bad_sequence},
                                                                    {"secoc", r.ecu_secoc_rejected}}
                                                   : nlohmann::json()}};
  if (!r.faults.is_null()) j["faults"] = r.faults;
  j["traces"] = o.traces;
  j["run_phase"] = r.run_phase;
  // The control path end to end, host clock (sim_host/host_sim/command_latency.hpp).
  auto& lat = j["latency"]["vehicle_state_to_speed_command_us"] = percentiles_us(h.command_latency);
  lat["by_node"] = nlohmann::json::array();
  for (std::size_t k = 0; k < h.command_latency_by_node.size(); ++k) {
    const auto& x = h.command_latency_by_node[k];
    lat["by_node"].push_back({{"node", k + 1},
                              {"p50", x.percentile(0.5) / 1e3},
                              {"p99", x.percentile(0.99) / 1e3},
                              {"max", x.max() / 1e3}});
  }
  auto& rs = j["restarts"] = nlohmann::json::array();
  for (const auto& x : h.restarts)
    rs.push_back({{"node", x.node}, {"t_s", x.t_s},
                  {"mode_before", dbc::to_string(static_cast<dbc::Mode>(x.mode_before))},
                  {"first_status_t_s", x.first_status_t_s}, {"controlled_t_s", x.controlled_t_s},
                  {"plan_t_s", x.plan_t_s}});
  auto& ss = j["stalls"] = nlohmann::json::array();
  for (const auto& x : h.stalls)
    ss.push_back({{"node", x.node}, {"t_s", x.t_s}, {"ms", x.ms}, {"stopped_ms", x.stopped_ms},
                  {"resumed_t_s", x.resumed_t_s}, {"back_t_s", x.back_t_s}, {"missed_ticks", x.missed_ticks}});
  if (o.host.clock == ClockMode::realtime)
    j["release"] = {{"ticks", h.release.ticks},         {"max_late_us", h.release.max_late_us},
                    {"mean_late_us", h.release.mean_late_us}, {"late_over_1ms", h.release.late_over_1ms},
                    {"host_overruns", h.release.overruns}, {"sched_policy", h.release.sched_policy}};
  auto& es = j["ecus"] = nlohmann::json::array();
  for (const auto& e : h.ecus) {
    const auto idx = static_cast<std::size_t>(e.node - 1);
    auto modes = nlohmann::json::array();
    for (const auto& m : e.modes) modes.push_back({{"t_s", m.t_s}, {"mode", dbc::to_string(static_cast<dbc::Mode>(m.mode))}});
    es.push_back({{"node", e.node}, {"ready", e.ready}, {"leader", e.leader}, {"deadline_misses", e.deadline_misses},
                  {"overruns", e.overruns}, {"max_exec_us", e.max_exec_us}, {"e2e_errors", e.e2e_errors},
                  {"rx_drops", e.rx_drops}, {"task_load_pct", e.task_load_pct}, {"modes", modes},
                  {"command_lost_ticks", e.command_lost_ticks},
                  {"timing", idx < r.ecu_timing.size() ? r.ecu_timing[idx] : nlohmann::json()}});
  }
  std::ofstream f(path);
  f << j.dump(2) << "\n";
  f.flush();
  if (!f) throw std::runtime_error(fmt::format("{}: write failed: {}", path, std::strerror(errno)));
}

}  // namespace gw::sim

#include "sim_host/bus_run/bus_run.hpp"

#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <optional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "firmware/ecu_node/ecu_node.hpp"
#include "hal/factory/can_port_factory.hpp"
#include "hal/posix/posix_clock.hpp"
#include "hal/ringbus/ubus.hpp"
#include "sim_host/bus_run/bus_transport.hpp"
#include "sim_host/bus_run/ecu_reports.hpp"
#include "sim_host/bus_run/ubus_namespace.hpp"
#include "sim_host/host_sim/ecu_processes.hpp"
#include "sim_host/host_sim/host_simulator.hpp"
#include "sim_host/host_sim/progress_line.hpp"
#include "sim_host/runner/ecu_config.hpp"
#include "sim_host/target/target_image.hpp"
#include "sim_host/target/target_report.hpp"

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
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

// Per-vehicle file names inside the results folder (can/, ecu/): gwNN whatever the bus.
std::string channel_name(int k) { return fmt::format("gw{:02}", k); }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void sleep_ms(long ms) {
  const timespec step{0, ms * 1'000'000};
  nanosleep(&step, nullptr);
}

// One bus run, in the order run() takes its steps. A step that cannot go on sets the
// outcome's exit code and error and returns false. The members are declared in the order the
// steps create them, so they go in reverse at the end: the host simulator, the ECUs (nodes
// freed; processes killed and reaped), the signal handlers, the ports, and last the ubus
// channels and their lock.
class BusRun {
 public:
  BusRun(const Scenario& s, const BusRunOptions& o)
      : s_(s), o_(o), n_(static_cast<int>(s.platoon.size())), restarts_of_(static_cast<std::size_t>(n_), 0) {}
  BusRunOutcome run();

 private:
  bool fail(int code, std::string msg) {
    r_.exit_code = code;
    r_.error = std::move(msg);
    return false;
  }
  bool check_transport();
  bool claim_ubus_channels();
  bool find_ecu_binary();
  void prepare_outputs();
  bool open_host_ports();
  void start_inproc_ecus();
  void boot_inproc_node(int index0);
  void restart_inproc_node(int node);
  bool spawn_ecus();
  bool start_target(int k, std::string& uri);
  void write_target_report(int k) const;
  std::vector<std::string> ecu_command_line(int k) const;
  void restart_ecu_process(int node);
  std::function<bool(int)> join_test();
  void announce_attach() const;
  bool wait_for_ecus();
  bool run_host();
  void collect_outcome();

  // Vehicle k's channel name (ubus: in this run's namespace), SocketCAN interface, and file
  // with `suffix` in ecu/.
  std::string bus_channel(int k) const { return t_.scheme == "ubus" ? ubus_ns_.channel(k) : channel_name(k); }
  std::string interface(int k) const { return fmt::format("{}{}", t_.prefix, k); }
  bool is_target(int k) const { return o_.target_node == k; }
  std::string target_socket(int k) const { return fmt::format("/tmp/gw{}-target-{:02}.sock", ::getpid(), k); }
  std::string ecu_file(int k, const std::string& suffix) const {
    return fmt::format("{}/ecu/{}.{}", o_.out_dir, channel_name(k), suffix);
  }

  const Scenario& s_;
  const BusRunOptions& o_;
  const int n_;
  BusRunOutcome r_;
  BusTransport t_;
  bool spawn_ = false;  // this run starts the ECU processes (not inproc, not attached)
  UbusNamespace ubus_ns_;
  std::string ecu_binary_;
  HostConfig cfg_;
  std::vector<std::unique_ptr<hal::CanPort>> host_ports_, ecu_ports_;  // ecu_ports_: inproc only
  std::vector<std::string> uris_;  // each channel's URI without options
  std::string wake_option_;        // ring buses: "?wake=<the run's wake group>", else ""
  std::optional<StopSignals> signals_;
  EcuProcesses procs_;
  // In-process ECUs: one EcuNode per vehicle (≈ 945 KB each with its DP workspace, on the
  // heap), each on its own clock over its channel.
  std::vector<std::unique_ptr<EcuClock>> clocks_;
  std::vector<std::unique_ptr<gw::fw::EcuNode>> nodes_;
  HostHooks hooks_;
  std::vector<long> rx_before_;  // socketcan, spawned: receivers per interface before the ECUs started
  std::vector<std::vector<std::string>> node_args_;  // spawned: each node's command line, for a restart
  std::vector<int> restarts_of_;
  std::optional<ProgressLine> line_;
  std::optional<RunPhaseMeter> meter_;
  std::unique_ptr<HostSimulator> host_;
};

BusRunOutcome BusRun::run() {
  r_.transport = o_.bus;
  if (!check_transport() || !claim_ubus_channels() || !find_ecu_binary()) return std::move(r_);
  prepare_outputs();
  if (!open_host_ports()) return std::move(r_);
  signals_.emplace();
  cfg_.stop_flag = &g_stop;
  if (t_.scheme == "inproc")
    start_inproc_ecus();
  else if (spawn_ && !spawn_ecus())
    return std::move(r_);
  if (!wait_for_ecus() || !run_host()) return std::move(r_);
  collect_outcome();
  return std::move(r_);
}

bool BusRun::check_transport() {
  t_ = parse_bus_transport(o_.bus, o_.attach, s_.plan_fd, n_);
  if (t_.exit_code != 0) return fail(t_.exit_code, t_.error);
  spawn_ = t_.scheme != "inproc" && !o_.attach;
  return true;
}

// ubus channel names: --bus ubus:NAME gives NAME01..NAMENN; plain ubus gives this run's
// own gw<pid>-01.. (spawned) or gw01.. (attached: the names the HIL ECUs are told).
bool BusRun::claim_ubus_channels() {
  if (t_.scheme != "ubus") return true;
  const std::string ns = !t_.prefix.empty() ? t_.prefix
                         : o_.attach        ? std::string("gw")
                                            : fmt::format("gw{}-", ::getpid());
  if (auto e = ubus_ns_.claim(ns, n_); !e.empty()) return fail(2, e);
  return true;
}

bool BusRun::find_ecu_binary() {
  ecu_binary_ = o_.ecu_binary.empty() ? default_ecu_binary() : o_.ecu_binary;
  if (spawn_ && (ecu_binary_.empty() || ::access(ecu_binary_.c_str(), X_OK) != 0))
    return fail(2, fmt::format("cannot find the ECU executable{}{} (use --ecu-binary <path>)",
                               ecu_binary_.empty() ? "" : " ", ecu_binary_));
  return true;
}

// The host's configuration (its candump logs in can/) and the results folders.
void BusRun::prepare_outputs() {
  cfg_ = o_.host;
  cfg_.trace_dir = o_.traces ? o_.out_dir + "/can" : std::string();
  if (o_.traces) std::filesystem::create_directories(cfg_.trace_dir);
  if (spawn_) std::filesystem::create_directories(o_.out_dir + "/ecu");
}

// Host ports (and, for ubus spawned runs, fresh channels and wake group: an old ring of a
// previous run would still count its nodes); inproc: each ECU's port on the same channel too.
bool BusRun::open_host_ports() {
  // The ring buses: the host's ports and every ECU's on one wake group, so the host's flush
  // at the end of a lockstep tick wakes all ECUs with one call.
  const std::string group = t_.scheme == "ubus" ? ubus_ns_.wake_group() : t_.scheme == "inproc" ? "gwwake" : "";
  if (!group.empty()) wake_option_ = "?wake=" + group;
  if (t_.scheme == "ubus" && spawn_) hal::ubus_remove(group);
  for (int k = 1; k <= n_; ++k) {
    const std::string ch = bus_channel(k);
    std::string uri =
        t_.scheme == "socketcan" ? fmt::format("socketcan:{}", interface(k)) : fmt::format("{}:{}", t_.scheme, ch);
    if (t_.scheme == "ubus" && spawn_) hal::ubus_remove(ch);
    std::string err;
    if (is_target(k) && !start_target(k, uri)) return false;
    auto port = hal::open_can_port(is_target(k) ? uri : uri + wake_option_, err);
    if (!port) return fail(1, fmt::format("cannot open channel {}: {}", uri, err));
    host_ports_.push_back(std::move(port));
    if (t_.scheme == "inproc") {
      auto ep = hal::open_can_port(uri + wake_option_, err);
      if (!ep) return fail(1, fmt::format("cannot open channel {}: {}", uri, err));
      ecu_ports_.push_back(std::move(ep));
    }
    uris_.push_back(uri);
  }
  return true;
}

void BusRun::start_inproc_ecus() {
  clocks_.resize(static_cast<std::size_t>(n_));
  nodes_.resize(static_cast<std::size_t>(n_));
  for (int i = 0; i < n_; ++i) boot_inproc_node(i);
  hooks_.restart_node = [this](int node) { restart_inproc_node(node); };
  if (cfg_.clock == ClockMode::lockstep) {
    // The nodes run back to back on this thread without sleeping: one CPU-time checkpoint
    // for all of them (hal::CpuWindow) instead of a CPU-time read per measured span.
    hooks_.after_send = [this] {
      const hal::CpuWindow window;
      for (auto& nd : nodes_) nd->service();
    };
  } else {
    // Real time in one process: each node's release follows the host's tick.
    hooks_.after_send = [this] {
      for (std::size_t i = 0; i < nodes_.size(); ++i) nodes_[i]->service_release(clocks_[i]->release_now());
    };
  }
}

// A fresh clock over vehicle index0's channel and a fresh node image from init() on it.
void BusRun::boot_inproc_node(int index0) {
  const auto i = static_cast<std::size_t>(index0);
  clocks_[i] = std::make_unique<EcuClock>(cfg_.clock, *ecu_ports_[i]);
  nodes_[i] = std::make_unique<gw::fw::EcuNode>();
  const auto opt = make_ecu_node_options(s_, index0, o_.deterministic);
  nodes_[i]->init(make_ecu_calibration(s_, index0), clocks_[i]->port(), clocks_[i]->clock(), opt);
}

// A power cycle: the node's RAM is lost (trajectory cache included) and a fresh image
// starts from init() on its channel; the E2E rejections it counted stay in the outcome.
void BusRun::restart_inproc_node(int node) {
  const auto& old = nodes_[static_cast<std::size_t>(node - 1)];
  r_.ecu_e2e_bad_crc += old->decoder().drops(gw::fw::DropReason::bad_crc);
  r_.ecu_e2e_bad_sequence += old->decoder().drops(gw::fw::DropReason::bad_sequence);
  boot_inproc_node(node - 1);
}

bool BusRun::spawn_ecus() {
  if (t_.scheme == "socketcan")
    for (int k = 1; k <= n_; ++k) rx_before_.push_back(socketcan_receivers(interface(k)));
  node_args_.resize(static_cast<std::size_t>(n_));
  for (int k = 1; k <= n_; ++k) {
    if (is_target(k)) continue;  // started with its channel (start_target)
    std::vector<std::string> args = ecu_command_line(k);
    std::string err;
    if (!procs_.spawn(k, ecu_binary_, args, ecu_file(k, "out"), err)) return fail(1, err);
    node_args_[static_cast<std::size_t>(k - 1)] = std::move(args);
  }
  hooks_.check_nodes = [this] { return procs_.poll_exited(); };
  hooks_.pause_node = [this](int node, bool stop) { (void)procs_.pause(node, stop); };
  hooks_.restart_node = [this](int node) { restart_ecu_process(node); };
  return true;
}

std::vector<std::string> BusRun::ecu_command_line(int k) const {
  std::vector<std::string> args{"--scenario", o_.scenario_arg, "--node", std::to_string(k), "--bus",
                                uris_[static_cast<std::size_t>(k - 1)] + wake_option_, "--clock", to_string(cfg_.clock)};
  if (o_.deterministic) args.push_back("--deterministic");
  args.push_back("--stats-json");
  args.push_back(ecu_file(k, "json"));
  if (o_.ecu_traces) {
    args.push_back("--trace");
    args.push_back(ecu_file(k, "log"));
  }
  return args;
}

// A power cycle of an ECU process: SIGKILL, and the same node started again (its output
// goes to ecu/gwNN.restartK.out). In lockstep the host waits until the new process has
// joined its channel, so it sees the next SimSync; in real time the platoon drives on and
// the node is back when it is (HostSimulator gives it kRestartGraceS).
void BusRun::restart_ecu_process(int node) {
  const auto i = static_cast<std::size_t>(node - 1);
  ++restarts_of_[i];
  const long joined_before = t_.scheme == "ubus" ? hal::ubus_ports_opened(bus_channel(node)) : -1;
  std::string err;
  if (!procs_.respawn(node, ecu_binary_, node_args_[i], ecu_file(node, fmt::format("restart{}.out", restarts_of_[i])),
                      err)) {
    fmt::print(stderr, "greenwave: {}\n", err);  // the host then reports the node dead
    return;
  }
  if (cfg_.clock != ClockMode::lockstep || joined_before < 0) return;
  const auto t0 = std::chrono::steady_clock::now();
  while (hal::ubus_ports_opened(bus_channel(node)) <= joined_before && seconds_since(t0) < o_.attach_timeout_s)
    sleep_ms(1);
}

// How the host tells that ECU k has joined its channel; empty when it cannot. ubus: the ring
// counts the ports ever opened on it, 1 for the host's own and 2 once the ECU has joined (from
// then on the ECU receives everything the host publishes, so nothing needs to be re-sent and
// traces stay deterministic); attached (HIL) ECUs may start before or after this host.
// SocketCAN, spawned: each interface has a receiver more than before our ECUs started (the
// kernel's receive lists). SocketCAN, attached: the host cannot tell who is on an interface,
// so an absent ECU shows as a late first tick, named by node.
std::function<bool(int)> BusRun::join_test() {
  // The target's UART is connected once its port opened: QEMU holds what the host sends
  // until the image reads it, so the target sees every frame from the first.
  if (t_.scheme == "ubus")
    return [this](int k) { return is_target(k) || hal::ubus_ports_opened(bus_channel(k)) >= 2; };
  if (t_.scheme == "socketcan" && spawn_ && !rx_before_.empty() && rx_before_.front() >= 0)
    return [this](int k) { return socketcan_receivers(interface(k)) > rx_before_[static_cast<std::size_t>(k - 1)]; };
  return {};
}

void BusRun::announce_attach() const {
  const std::string first = bus_channel(1);
  std::printf("attach: waiting up to %.0f s for the ECUs on ubus:%s..%s (greenwave-ecu --scenario %s --node K "
              "--bus ubus:%sKK --clock %s)\n",
              o_.attach_timeout_s, first.c_str(), bus_channel(n_).c_str(), o_.scenario_arg.c_str(),
              first.substr(0, first.size() - 2).c_str(), to_string(cfg_.clock));
  std::fflush(stdout);
}

// Every ECU joins its channel before the first frame is sent (a node that joins later would
// never see the first SimSync), within attach_timeout_s.
bool BusRun::wait_for_ecus() {
  const std::function<bool(int)> joined = join_test();
  if (!joined) return true;
  if (o_.attach && t_.scheme == "ubus") announce_attach();
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 1; k <= n_; ++k) {
    while (!joined(k)) {
      if (auto dead = procs_.poll_exited(); !dead.empty())
        return fail(1, fmt::format("ECU node {} {} before joining its channel", dead.front().node, dead.front().why));
      if (g_stop.load()) return fail(1, "interrupted while waiting for the ECUs to attach");
      if (seconds_since(t0) > o_.attach_timeout_s)
        return fail(1, fmt::format("ECU node {} did not join channel {} within {:.0f} s", k,
                                   uris_[static_cast<std::size_t>(k - 1)], o_.attach_timeout_s));
      sleep_ms(2);
    }
  }
  return true;
}

// The HostSimulator over the host ports, with the progress line and the run-phase meter.
bool BusRun::run_host() {
  std::vector<double> lights;
  for (const auto& l : s_.lights) lights.push_back(l.position_m);
  line_.emplace(stderr, o_.progress, std::move(lights));
  if (o_.progress) hooks_.progress = [this](const Progress& p) { line_->update(p); };
  std::vector<pid_t> ecu_pids;
  for (const auto& p : procs_.processes()) ecu_pids.push_back(p.pid);
  meter_.emplace(o_.heap_probe, std::move(ecu_pids));
  hooks_.run_phase = [this](bool running) { running ? meter_->begin() : meter_->end(); };
  try {
    host_ = std::make_unique<HostSimulator>(s_, cfg_, std::move(host_ports_), hooks_);
  } catch (const std::exception& e) {  // a trace file that cannot be created
    return fail(1, e.what());
  }
  try {
    r_.host = host_->run();
  } catch (const std::exception& e) {  // the plant failed mid-run (a SUMO server gone)
    return fail(1, e.what());
  }
  r_.run_phase = meter_->report(r_.host.run_ticks);
  line_->finish();
  return true;
}

// Vehicle k's ECU as the target image under QEMU: its calibration sector in ecu/gwKK.cal, QEMU
// listening on a UNIX socket for UART0, the console in ecu/gwKK.out; `uri` becomes the SLCAN
// link the host opens once QEMU is up.
bool BusRun::start_target(int k, std::string& uri) {
  std::string err;
  const auto cal = target_calibration(s_, k - 1, o_.deterministic, err);
  std::filesystem::create_directories(o_.out_dir + "/ecu");
  if (cal.empty() || !write_target_calibration(ecu_file(k, "cal"), cal, err)) return fail(1, err);
  const std::string sock = target_socket(k);
  std::filesystem::remove(sock);
  QemuTarget t;
  t.qemu = o_.qemu;
  t.elf = o_.target_image;
  t.calibration = ecu_file(k, "cal");
  t.can_socket = sock;
  t.icount_shift = o_.target_icount_shift;
  std::vector<std::string> argv = qemu_command(t);
  argv.erase(argv.begin());
  if (!procs_.spawn(k, o_.qemu, argv, ecu_file(k, "out"), err)) return fail(1, err);
  const auto t0 = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(sock)) {
    if (auto dead = procs_.poll_exited(); !dead.empty())
      return fail(1, fmt::format("the target ECU of vehicle {} (QEMU) {} before listening on {} (see {})", k,
                                 dead.front().why, sock, ecu_file(k, "out")));
    if (seconds_since(t0) > o_.attach_timeout_s)
      return fail(1, fmt::format("the target ECU of vehicle {} (QEMU) did not open {} within {:.0f} s", k, sock,
                                 o_.attach_timeout_s));
    sleep_ms(5);
  }
  uri = "slcan:" + sock;
  return true;
}

// The target's console report as ecu/gwKK.json, the schema of a greenwave-ecu --stats-json.
void BusRun::write_target_report(int k) const {
  std::filesystem::remove(target_socket(k));
  std::ifstream in(ecu_file(k, "out"));
  const std::string console((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string why;
  const nlohmann::json j = target_stats_json(console, o_.target_icount_shift, why);
  if (j.is_null()) {
    fmt::print(stderr, "greenwave: target ECU of vehicle {}: {} ({})\n", k, why, ecu_file(k, "out"));
    return;
  }
  std::ofstream out(ecu_file(k, "json"));
  out << j.dump(2) << "\n";
}

// The ECUs' own reports (spawned processes once reaped) and the run's verdict.
void BusRun::collect_outcome() {
  r_.host.result.transport = t_.scheme == "socketcan" ? o_.bus : t_.scheme;
  if (spawn_) procs_.reap_all(5.0);
  if (o_.target_node > 0) write_target_report(o_.target_node);
  std::vector<std::string> stats_files;
  if (spawn_)
    for (int k = 1; k <= n_; ++k) stats_files.push_back(ecu_file(k, "json"));
  collect_ecu_reports(r_, s_, nodes_, stats_files);
  sum_ecu_rejections(r_);
  if (!r_.host.ok) {
    r_.exit_code = 1;
    r_.error = r_.host.error;
  }
}

}  // namespace

BusRunOutcome run_bus(const Scenario& s, const BusRunOptions& o) {
  BusRun run(s, o);
  return run.run();
}

}  // namespace gw::sim

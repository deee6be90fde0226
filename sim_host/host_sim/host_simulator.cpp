#include "sim_host/host_sim/host_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>

#include "can_dbc/greenwave_dbc.hpp"
#include "hal/posix/posix_clock.hpp"
#include "sim_host/host_sim/command_latency.hpp"
#include "sim_host/host_sim/command_watchdog.hpp"
#include "sim_host/host_sim/ecu_supervisor.hpp"
#include "sim_host/host_sim/host_failure.hpp"
#include "sim_host/host_sim/frame_router.hpp"
#include "sim_host/host_sim/host_channel.hpp"
#include "sim_host/host_sim/host_frames.hpp"
#include "sim_host/host_sim/host_result.hpp"
#include "sim_host/host_sim/host_secoc.hpp"
#include "sim_host/host_sim/release_pacer.hpp"
#include "sim_host/host_sim/rt_priority.hpp"
#include "sim_host/host_sim/tick_barrier.hpp"
#include "sim_host/host_sim/v2v_relay.hpp"
#include "sim_host/world/builtin_plant.hpp"
#include "sim_host/world/world.hpp"
#include "sim_host/trace/trace_clock.hpp"

namespace gw::sim {

namespace {

// A frame the DBC has the ECU send: what EcuTickDone.FramesSent counts.
bool sent_by_ecu(const hal::CanFrame& f) {
  const int i = dbc::find_message_index(f.id);
  return !f.extended && i >= 0 && dbc::kMessages[static_cast<std::size_t>(i)].sender == dbc::Node::ecu;
}

// Wait slices: the host re-checks the stop flag and the ECU processes this often.
constexpr std::uint64_t kWaitSliceUs = 20'000;
// Frames the lockstep gather polls off a channel between two looks at its deadline.
constexpr unsigned kPollsPerCheck = 64;

// Capacities reserved before the run (a vector grows past them only in an unusual run, and
// then allocates): ISO-TP frames relayed onto one channel in one tick (an ECU sends at most a
// block of consecutive frames per tick), frames the fault seam returns
// for one frame (dropped, passed, duplicated, plus the held ones due now).
constexpr std::size_t kIsoTpRelayReserve = 64;
constexpr std::size_t kFaultScratchReserve = 256;

}  // namespace

// The run orchestration: the planning phase (Hold ticks until every ECU is ready), the run
// phase (Run ticks until the route end or t_max), one exchange per tick (the host's frames
// out, the ECUs' frames in, lockstep or real time) and the outcome. The jobs it hands out:
// FrameRouter (frames between neighbours), V2vRelay (the radio), World (plants, lights,
// metrics), EcuSupervisor (restarts, stalls, heartbeats), ReleasePacer (real-time releases),
// CommandWatchdog (the drivelines' command supervision), HostSecOc, HostTrace.
struct HostSimulator::Impl {
  const Scenario& s;
  HostConfig cfg;
  HostHooks hooks;
  std::unique_ptr<HostTrace> trace;  // the candump logs, null without cfg.trace_dir
  std::vector<std::unique_ptr<HostChannel>> ch;
  std::size_t n = 0;
  double tick_s = 0.01;
  long spat_every = 10;
  World world;
  std::vector<double> commands;
  std::vector<EcuReport> reports;
  FrameRouter router;
  V2vRelay relay;
  HostOutcome out;
  bool released = false;
  long syncs_sent = 0;  // SimSyncs sent, Hold ticks included (the V2V relay and trace time count in them)
  hal::PosixClock clock;  // CLOCK_MONOTONIC: waits, real-time releases, wall durations
  ReleasePacer pacer;     // real time: the host's tick releases
  std::uint64_t start_ns = 0, wall_start_us = 0;
  std::vector<TickBarrier> barrier;  // lockstep: this tick's barrier per channel (reset each tick)
  FrameFaults* faults = nullptr;     // cfg.faults, or null
  EcuSupervisor supervisor;          // restarts, stalls, heartbeats of the ECUs
  // Scratch, reserved once: what the fault seam lets through for one frame, host → ECU
  // (down) and ECU → host (up).
  std::vector<hal::CanFrame> wire, wire_up;
  Progress progress;                 // report_progress's, reused
  std::unique_ptr<HostSecOc> secoc;  // SPaT signing and beacon MAC relay (scenario [secoc])
  CommandWatchdog watchdog;          // the drivelines' command supervision
  CommandLatency latency;            // VehicleState sent → SpeedCommand received, per vehicle

  Impl(const Scenario& sc, HostConfig c, std::vector<std::unique_ptr<hal::CanPort>> ports, HostHooks h)
      : s(sc),
        cfg(std::move(c)),
        hooks(std::move(h)),
        n(sc.platoon.size()),
        tick_s(sc.rates.control_period_s),
        spat_every(std::max(1L, std::lround(1.0 / (sc.rates.spat_hz * sc.rates.control_period_s)))),
        world(sc, cfg.plant ? cfg.plant() : std::make_unique<BuiltinPlant>(sc), kBusController),
        commands(sc.platoon.size(), 0.0),
        reports(sc.platoon.size()),
        router(sc.platoon.size(), kIsoTpRelayReserve),
        relay(static_cast<int>(sc.platoon.size()), cfg.v2v, sc.rates.control_period_s),
        pacer(clock, sc.rates.control_period_s),
        barrier(sc.platoon.size()),
        faults(cfg.faults.get()),
        supervisor(sc.platoon.size(), cfg.clock == ClockMode::realtime, cfg.heartbeat_timeout_s, faults, hooks, clock),
        watchdog(sc.platoon.size(), sc.rates.control_period_s),
        latency(sc.platoon.size()) {
    if (ports.size() != n) throw std::invalid_argument("HostSimulator: one port per vehicle is required");
    if (!cfg.trace_dir.empty()) {
      std::vector<std::string> paths, ifaces;
      for (std::size_t k = 0; k < n; ++k) {
        ifaces.push_back(fmt::format("{}{:02}", cfg.channel_prefix, k + 1));
        paths.push_back(fmt::format("{}/{}.log", cfg.trace_dir, ifaces.back()));
      }
      trace = std::make_unique<HostTrace>(paths, ifaces);
      if (trace->failed()) throw std::runtime_error(trace->error());
    }
    for (std::size_t k = 0; k < n; ++k) {
      ch.push_back(std::make_unique<HostChannel>(static_cast<int>(k) + 1, std::move(ports[k]), trace.get(), k));
      // Lockstep: the ECUs wake once per tick, all together, at flush_wakes().
      if (cfg.clock == ClockMode::lockstep) ch.back()->defer_wakes(true);
      reports[k].node = static_cast<int>(k) + 1;
    }
    if (s.secoc) secoc = std::make_unique<HostSecOc>(s.secoc_keys.keys.at("spat"), n);
    if (cfg.light_change.active() && !world.set_light_change(cfg.light_change))
      throw std::invalid_argument("HostSimulator: a light program change needs the built-in plant");
    // Everything the run phase appends to is sized here: the tick loop does not allocate
    // (tests/host_sim/host_heap_test.py).
    for (auto& r : reports) r.reserve_mode_log();
    wire.reserve(kFaultScratchReserve);
    wire_up.reserve(kFaultScratchReserve);
    progress.past_light.reserve(s.lights.size());
  }

  double sim_now(long tick) const { return released ? static_cast<double>(tick) * tick_s : 0.0; }
  // The decoders' time of every frame of one tick: computed once per tick.
  std::uint32_t now_ms(long tick) {
    if (tick != ms_tick || released != ms_released) {
      ms_tick = tick;
      ms_released = released;
      ms = static_cast<std::uint32_t>(std::lround(sim_now(tick) * 1000.0));
    }
    return ms;
  }
  long ms_tick = -1;
  bool ms_released = false;
  std::uint32_t ms = 0;

  // One ECU frame received on channel k during `tick`. For EcuTickDone(tick) returns the
  // number of frames it counts (FramesSent), else nothing.
  std::optional<std::uint32_t> handle(std::size_t k, const hal::CanFrame& f, long tick) {
    if (f.id == dbc::V2vBeaconTx::kId && f.len == dbc::V2vBeaconTx::kDlc && !f.extended &&
        !(faults && faults->v2v_lost(k, sim_now(tick)))) {
      // The radio carries the bytes as sent; the successor's E2E check judges them.
      relay.on_transmit(static_cast<int>(k), f, syncs_sent, sim_now(tick));
    }
    if (secoc && f.id == dbc::V2vAuthTx::kId) secoc->on_beacon_auth(k, f);
    std::optional<std::uint32_t> done;
    const auto r = ch[k]->decoder().decode(f, now_ms(tick), [&](const auto& m) {
      using M = std::decay_t<decltype(m)>;
      if constexpr (std::is_same_v<M, dbc::SpeedCommand>) {
        commands[k] = m.desired_accel;
        watchdog.on_command(k, tick);
        latency.on_command(k, clock.monotonic_raw_ns());
      } else if constexpr (std::is_same_v<M, dbc::EcuTickDone>) {
        if (m.tick == static_cast<std::uint32_t>(tick) && m.node_id == k + 1) done = m.frames_sent;
        auto& rep = reports[k];
        if (m.overrun == dbc::Overrun::overrun) ++rep.overruns;
        rep.max_exec_us = std::max<std::uint32_t>(rep.max_exec_us, m.control_exec_time);
      } else if constexpr (std::is_same_v<M, dbc::EcuStatus>) {
        on_status(k, m, tick);
      }
    });
    if (r.accepted) {
      router.route(k, f, r.iso_tp);
    } else {
      ++out.host_rx_drops;
    }
    if (done) supervisor.on_tick_done(k, sim_now(tick), tick_s);
    return done;
  }

  // One frame as it came off channel k: the lockstep barrier counts it as sent; the fault
  // seam decides what of it the host receives. Returns what handle() returns for it.
  std::optional<std::uint32_t> take_frame(std::size_t k, const hal::CanFrame& f, long tick) {
    if (!faults || f.id == dbc::EcuTickDone::kId) return handle(k, f, tick);
    wire_up.clear();
    faults->up(k, f, tick, sim_now(tick), wire_up);
    for (const auto& g : wire_up) (void)handle(k, g, tick);
    return std::nullopt;
  }

  // Frames the fault seam held back and releases now, received before this tick's own.
  void take_held(long tick) {
    if (!faults) return;
    for (std::size_t k = 0; k < n; ++k) {
      wire_up.clear();
      faults->up_due(k, tick, wire_up);
      for (const auto& g : wire_up) (void)handle(k, g, tick);
    }
  }

  // Sends one host frame on channel k through the fault seam.
  void put(std::size_t k, const hal::CanFrame& f, long tick) {
    if (!faults) {
      ch[k]->send(f);
      return;
    }
    wire.clear();
    faults->down(k, f, tick, sim_now(tick), wire);
    for (const auto& g : wire) ch[k]->send(g);
  }

  void on_status(std::size_t k, const dbc::EcuStatus& m, long tick) {
    auto& rep = reports[k];
    const int mode = static_cast<int>(m.mode);
    if (released) supervisor.on_status(k, m.mode, sim_now(tick));
    if (released && mode != rep.mode) {
      rep.log_mode(sim_now(tick), mode);
    }
    rep.mode = mode;
    rep.deadline_misses = m.deadline_misses;
    rep.e2e_errors = m.e2e_errors;
    rep.rx_drops = m.rx_drops;
    rep.task_load_pct = m.task_load;
    if (!rep.ready && m.mode != dbc::Mode::standby) {
      rep.ready = true;
      rep.leader = m.mode == dbc::Mode::dp_tracking;
      rep.condition1 = m.condition1 == dbc::Condition1::met;
      rep.condition2 = m.condition2 == dbc::Condition2::met;
    }
  }

  // Lockstep traces carry bus time: SimSync number × period (docs/trace_inspection.md).
  void begin_trace_tick() {
    if (cfg.clock != ClockMode::lockstep) return;
    const auto us = static_cast<std::uint64_t>(std::llround(static_cast<double>(syncs_sent) * tick_s * 1e6));
    for (auto& c : ch) c->begin_trace_tick(us);
  }

  void send_tick(long tick, dbc::SimSyncCommand cmd) {
    const double t = sim_now(tick);
    const hal::CanFrame sync = sim_sync_frame(static_cast<std::uint32_t>(tick), tick_s, cmd);  // the same on every channel
    begin_trace_tick();
    for (std::size_t k = 0; k < n; ++k) {
      auto& c = *ch[k];
      if (faults) {
        wire.clear();
        faults->down_due(k, tick, t, wire);
        for (const auto& g : wire) c.send(g);
      }
      put(k, vehicle_state_frame(c.encoder(), world.state(k)), tick);
      if (cmd == dbc::SimSyncCommand::run) latency.on_state_sent(k, clock.monotonic_raw_ns());
      const RadarReading radar = world.radar(k);
      bool radar_valid = radar.valid;
      double gap = radar.valid ? radar.gap_m : 0.0;
      if (faults) faults->radar(k, t, radar_valid, gap);
      put(k, radar_frame(c.encoder(), radar_valid, gap, radar_valid ? radar.rel_speed_mps : 0.0), tick);
      const std::uint32_t anchor = gw::fw::secoc::anchor(cmd == dbc::SimSyncCommand::run, static_cast<std::uint32_t>(tick));
      hal::CanFrame auth;
      if (tick % spat_every == 0)
        for (std::size_t j = 0; j < world.light_count(); ++j) {
          const hal::CanFrame spat = spat_frame(c.encoder(), j, world.light(j, t), t);
          put(k, spat, tick);
          if (secoc && secoc->spat_auth(k, j, spat, anchor, auth)) put(k, auth, tick);
        }
      for (const auto& b : relay.due(static_cast<int>(k), syncs_sent)) {
        put(k, b, tick);
        if (secoc && k > 0 && secoc->beacon_auth(k - 1, b, auth)) put(k, auth, tick);
      }
      for (const auto& f : router.due(k)) put(k, f, tick);
      router.clear(k);
      c.send(sync);
    }
    flush_wakes();
    ++syncs_sent;
    if (hooks.after_send) hooks.after_send();
  }

  // Lockstep: every ECU whose SimSync went out since the last flush is woken now — one
  // system call for all channels on one wake group (the first flush rings it, the others
  // find nothing pending). Real time: the ports woke each ECU at send, nothing to do.
  void flush_wakes() {
    for (auto& c : ch) c->flush_wakes();
  }

  // A stop request (SIGINT, SIGTERM) ends the run phase where it is seen: what follows — the
  // failure's text, the stop frames, the results — is shutdown, which allocates, not the
  // measured run phase (the heap guard would report it as a run-phase allocation).
  bool stop_requested() {
    if (!cfg.stop_flag || !cfg.stop_flag->load()) return false;
    if (released && hooks.run_phase) hooks.run_phase(false);
    return true;
  }

  // A candump log that can no longer be written (full disk): the run stops, since a run
  // whose trace silently ends is not a run one can inspect.
  std::optional<Failure> trace_failure() const {
    if (trace && trace->failed()) return Failure{trace->error(), {}};
    return std::nullopt;
  }

  // Lockstep: every ECU's EcuTickDone(tick) and the frames it counts (TickBarrier), or the
  // failure naming who is late.
  std::optional<Failure> gather_lockstep(long tick) {
    std::fill(barrier.begin(), barrier.end(), TickBarrier{});
    take_held(tick);
    auto take = [&](std::size_t k, const hal::CanFrame& f) {
      if (const auto counted = take_frame(k, f, tick)) {
        barrier[k].on_tick_done(*counted);
      } else if (sent_by_ecu(f)) {  // another node on the channel (an attacker) is not the ECU
        barrier[k].on_frame();
      }
    };
    const std::uint64_t deadline = clock.now_ns() + static_cast<std::uint64_t>(cfg.tick_timeout_s * 1e9);
    for (std::size_t k = 0; k < n; ++k) {
      unsigned polled = 0;
      while (!barrier[k].complete()) {
        hal::CanFrame f;
        // What is already on the channel first: a poll reads no clock. The deadline and the
        // stop flag are still looked at every kPollsPerCheck frames, so that a node flooding
        // the channel cannot hold the host here.
        if (++polled % kPollsPerCheck != 0 && ch[k]->receive(f, 0) == hal::Status::ok) {
          take(k, f);
          continue;
        }
        const std::uint64_t now = clock.now_ns();
        if (now >= deadline) break;
        const auto slice = std::min<std::uint64_t>(kWaitSliceUs, (deadline - now) / 1000 + 1);
        if (ch[k]->receive(f, slice) == hal::Status::ok) {
          take(k, f);
          continue;
        }
        if (stop_requested()) return Failure{"interrupted (stop requested)", {}};
        if (auto dead = supervisor.dead(); !dead.empty()) return dead_failure(std::move(dead));
      }
    }
    std::vector<NodeFailure> late;
    for (std::size_t k = 0; k < n; ++k) {
      hal::CanFrame f;
      while (!barrier[k].complete() && ch[k]->receive(f, 0) == hal::Status::ok) take(k, f);
      if (!barrier[k].complete())
        late.push_back({static_cast<int>(k) + 1,
                        barrier[k].tick_done_seen()
                            ? fmt::format("EcuTickDone for tick {} arrived, but only {} of the {} frames it counts "
                                          "within {:.1f} s",
                                          tick, barrier[k].received(), barrier[k].expected(), cfg.tick_timeout_s)
                                     : fmt::format("no EcuTickDone for tick {} within {:.1f} s", tick, cfg.tick_timeout_s)});
    }
    if (late.empty()) return std::nullopt;
    // A late node may in fact be a dead one: say so.
    if (auto dead = supervisor.dead(); !dead.empty()) return dead_failure(std::move(dead));
    return Failure{fmt::format("ECU node(s) {} late: {}", node_list(late), late.front().why), late};
  }

  // Real time: sleep to the next absolute release, then take whatever the ECUs have sent.
  std::optional<Failure> gather_realtime(long tick) {
    pacer.wait(syncs_sent);
    take_held(tick);
    for (std::size_t k = 0; k < n; ++k) {
      hal::CanFrame f;
      while (ch[k]->receive(f, 0) == hal::Status::ok) (void)take_frame(k, f, tick);
    }
    if (stop_requested()) return Failure{"interrupted (stop requested)", {}};
    if (auto dead = supervisor.dead(); !dead.empty()) return dead_failure(std::move(dead));
    auto silent = supervisor.silent();
    if (silent.empty()) return std::nullopt;
    return Failure{fmt::format("ECU node(s) {} silent: {}", node_list(silent), silent.front().why), silent};
  }

  std::optional<Failure> exchange(long tick, dbc::SimSyncCommand cmd) {
    if (released && tick == cfg.delay_sync_tick && cfg.delay_sync_s > 0.0) {
      (void)clock.sleep_until_ns(clock.now_ns() + static_cast<std::uint64_t>(cfg.delay_sync_s * 1e9));
    }
    send_tick(tick, cmd);
    return cfg.clock == ClockMode::lockstep ? gather_lockstep(tick) : gather_realtime(tick);
  }

  void report_progress(long hold, double sim_s) {
    if (!hooks.progress) return;
    Progress& p = progress;
    p.past_light.clear();
    p.planning = !released;
    p.hold_ticks = hold;
    p.sim_s = sim_s;
    p.wall_s = static_cast<double>(clock.now_ns() - start_ns) / 1e9;
    p.vehicles = static_cast<int>(n);
    for (const auto& l : s.lights) {
      int c = 0;
      for (std::size_t i = 0; i < n; ++i) c += world.state(i).s_m > l.position_m ? 1 : 0;
      p.past_light.push_back(c);
    }
    hooks.progress(p);
  }

  void fail(Failure f) {
    out.ok = false;
    out.error = std::move(f.error);
    out.failures = std::move(f.nodes);
  }

  HostOutcome run() {
    if (cfg.clock == ClockMode::realtime) pacer.stats().sched_policy = apply_rt_priority(cfg.rt_priority);
    start_ns = clock.now_ns();
    wall_start_us = wall_clock_us();
    pacer.start(start_ns);
    supervisor.start();
    out.ok = true;
    // Planning phase: Hold ticks until every ECU reports a mode other than Standby.
    long hold = 0;
    while (out.ok) {
      if (std::all_of(reports.begin(), reports.end(), [](const EcuReport& r) { return r.ready; })) break;
      if (hold >= cfg.max_hold_ticks) {
        std::vector<NodeFailure> nr;
        for (const auto& r : reports)
          if (!r.ready) nr.push_back({r.node, "never left Standby"});
        fail({fmt::format("planning phase did not finish within {} hold ticks; not ready: node(s) {}", hold,
                          node_list(nr)),
              nr});
        break;
      }
      if (auto f = exchange(hold, dbc::SimSyncCommand::hold)) fail(std::move(*f));
      else if (auto t = trace_failure()) fail(std::move(*t));
      ++hold;
      if (hold % 100 == 0) report_progress(hold, 0.0);
    }
    out.hold_ticks = hold;
    out.planning_wall_s = static_cast<double>(clock.now_ns() - start_ns) / 1e9;
    if (out.ok) {
      released = true;
      watchdog.on_release();
      if (faults) faults->on_release();
      for (auto& r : reports) r.log_mode(0.0, r.mode);
      if (hooks.run_phase) hooks.run_phase(true);
      const auto ticks = static_cast<long>(std::ceil(s.route.t_max_s / tick_s));
      for (long k = 0; k < ticks; ++k) {
        if (stop_requested()) {
          fail({"interrupted (stop requested)", {}});
          break;
        }
        supervisor.between_ticks(sim_now(k), reports);
        if (auto t = trace_failure()) {
          fail(std::move(*t));
          break;
        }
        if (auto f = exchange(k, dbc::SimSyncCommand::run)) {
          fail(std::move(*f));
          break;
        }
        watchdog.apply(k, commands, reports);
        world.step(k, commands);
        out.run_ticks = k + 1;
        report_progress(hold, world.result().simulated_s);
        if (world.all_finished()) break;
      }
      if (hooks.run_phase) hooks.run_phase(false);
    }
    supervisor.finish();
    // Stop every ECU (a dead one simply does not read it) and keep everything recorded.
    begin_trace_tick();
    for (auto& c : ch) c->send(sim_sync_frame(static_cast<std::uint32_t>(out.run_ticks), tick_s, dbc::SimSyncCommand::stop));
    flush_wakes();
    if (hooks.after_send) hooks.after_send();
    if (trace) {
      trace->finish();
      if (out.ok)
        if (auto t = trace_failure()) fail(std::move(*t));
    }
    if (!cfg.trace_dir.empty())
      trace::write_trace_clock(cfg.trace_dir, {cfg.clock == ClockMode::lockstep, tick_s, out.hold_ticks, wall_start_us,
                                               wall_clock_us()});
    // Back to SCHED_OTHER for the result writing that follows.
    if (cfg.clock == ClockMode::realtime && cfg.rt_priority > 0) drop_rt_priority();
    out.wall_s = static_cast<double>(clock.now_ns() - start_ns) / 1e9;
    out.ecus = reports;
    out.command_latency = latency.all();
    out.command_latency_by_node = latency.by_node();
    out.release = std::move(pacer.stats());
    out.restarts = std::move(supervisor.restarts());
    out.stalls = std::move(supervisor.stalls());
    out.isotp_relayed = router.isotp_relayed();
    out.v2v_sent = relay.sent();
    out.v2v_lost = relay.lost();
    out.v2v_delivered = relay.delivered();
    for (const auto& c : ch) {
      out.host_e2e_bad_crc += c->decoder().drops(gw::fw::DropReason::bad_crc);
      out.host_e2e_bad_sequence += c->decoder().drops(gw::fw::DropReason::bad_sequence);
    }
    out.result = world.take_result();
    build_run_result(s, world, reports, out.result);
    return std::move(out);
  }
};

HostSimulator::HostSimulator(const Scenario& s, HostConfig cfg, std::vector<std::unique_ptr<hal::CanPort>> ports,
                             HostHooks hooks)
    : impl_(std::make_unique<Impl>(s, std::move(cfg), std::move(ports), std::move(hooks))) {}
HostSimulator::~HostSimulator() = default;
HostOutcome HostSimulator::run() { return impl_->run(); }

}  // namespace gw::sim

#include "sim_host/host_sim/host_simulator.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>

#include "can_dbc/greenwave_dbc.hpp"
#include "sim_host/host_sim/tick_barrier.hpp"
#include "sim_host/host_sim/command_watchdog.hpp"
#include "sim_host/host_sim/host_channel.hpp"
#include "sim_host/host_sim/host_frames.hpp"
#include "sim_host/host_sim/host_result.hpp"
#include "sim_host/host_sim/host_secoc.hpp"
#include "sim_host/host_sim/rt_priority.hpp"
#include "sim_host/host_sim/v2v_relay.hpp"
#include "sim_host/world/builtin_plant.hpp"
#include "sim_host/world/world.hpp"
#include "sim_host/trace/trace_clock.hpp"

namespace gw::sim {

namespace {

std::uint64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

void sleep_until_mono_ns(std::uint64_t t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / 1'000'000'000ULL);
  ts.tv_nsec = static_cast<long>(t % 1'000'000'000ULL);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

// A frame the DBC has the ECU send: what EcuTickDone.FramesSent counts.
bool sent_by_ecu(const hal::CanFrame& f) {
  const int i = dbc::find_message_index(f.id);
  return !f.extended && i >= 0 && dbc::kMessages[static_cast<std::size_t>(i)].sender == dbc::Node::ecu;
}

// Real time: how long a restarted ECU process may take to start and send its first
// EcuTickDone before the heartbeat check calls it silent (ASan start-up included).
constexpr double kRestartGraceS = 5.0;

// Wait slices: the host re-checks the stop flag and the ECU processes this often.
constexpr std::uint64_t kWaitSliceUs = 20'000;

// Capacities reserved before the run (a vector grows past them only in an unusual run, and
// then allocates): ISO-TP frames relayed onto one channel in one tick (an ECU sends at most a
// block of consecutive frames per tick), mode changes per ECU, frames the fault seam returns
// for one frame (dropped, passed, duplicated, plus the held ones due now).
constexpr std::size_t kIsoTpRelayReserve = 64;
constexpr std::size_t kModeChangesReserve = 64;
constexpr std::size_t kFaultScratchReserve = 256;

struct Failure {
  std::string error;
  std::vector<NodeFailure> nodes;
};

}  // namespace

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
  std::vector<std::vector<hal::CanFrame>> isotp_out;  // relayed frames due on each channel next tick
  V2vRelay relay;
  HostOutcome out;
  bool released = false;
  long seq = 0;  // SimSyncs sent, hold ticks included
  std::uint64_t start_ns = 0, rt_epoch_ns = 0, wall_start_us = 0;
  std::vector<std::uint64_t> last_seen_ns;
  std::vector<TickBarrier> barrier;  // lockstep: this tick's barrier per channel (reset each tick)
  double late_sum_us = 0.0;
  FrameFaults* faults = nullptr;     // cfg.faults, or null
  // Scratch, reserved once: what the fault seam lets through for one frame, host → ECU
  // (down) and ECU → host (up).
  std::vector<hal::CanFrame> wire, wire_up;
  Progress progress;                 // report_progress's, reused
  std::unique_ptr<HostSecOc> secoc;  // SPaT signing and beacon MAC relay (scenario [secoc])
  std::vector<long> last_cmd_tick;   // run tick of each vehicle's last SpeedCommand (watchdog)
  long cmd_timeout_ticks = 5;
  // ECU stall in progress (FrameFaults::stall_due): node (0 = none), when SIGCONT is due.
  int stalled_node = 0;
  std::uint64_t stall_start_ns = 0, stall_end_ns = 0;
  // A node restarted in real time is not "silent" until its first EcuTickDone or this time.
  std::vector<std::uint64_t> exempt_until_ns;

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
        isotp_out(sc.platoon.size()),
        relay(static_cast<int>(sc.platoon.size()), cfg.v2v, sc.rates.control_period_s),
        last_seen_ns(sc.platoon.size(), 0),
        barrier(sc.platoon.size()),
        faults(cfg.faults.get()),
        last_cmd_tick(sc.platoon.size(), 0),
        cmd_timeout_ticks(std::max(1L, std::lround(kCommandTimeoutS / sc.rates.control_period_s))),
        exempt_until_ns(sc.platoon.size(), 0) {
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
      reports[k].node = static_cast<int>(k) + 1;
    }
    if (s.secoc) secoc = std::make_unique<HostSecOc>(s.secoc_keys.keys.at("spat"), n);
    if (cfg.light_change.active() && !world.set_light_change(cfg.light_change))
      throw std::invalid_argument("HostSimulator: a light program change needs the built-in plant");
    // Everything the run phase appends to is sized here: the tick loop does not allocate
    // (tests/host_sim/host_heap_test.py).
    for (auto& q : isotp_out) q.reserve(kIsoTpRelayReserve);
    for (auto& r : reports) r.modes.reserve(kModeChangesReserve);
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
      relay.on_transmit(static_cast<int>(k), f, seq, sim_now(tick));
    }
    if (secoc && f.id == dbc::V2vAuthTx::kId) secoc->on_beacon_auth(k, f);
    std::optional<std::uint32_t> done;
    const auto r = ch[k]->decoder().decode(f, now_ms(tick), [&](const auto& m) {
      using M = std::decay_t<decltype(m)>;
      if constexpr (std::is_same_v<M, dbc::SpeedCommand>) {
        commands[k] = m.desired_accel;
        last_cmd_tick[k] = tick;
      } else if constexpr (std::is_same_v<M, dbc::EcuTickDone>) {
        if (m.tick == static_cast<std::uint32_t>(tick) && m.node_id == k + 1) done = m.frames_sent;
        auto& rep = reports[k];
        if (m.overrun == dbc::Overrun::overrun) ++rep.overruns;
        rep.max_exec_us = std::max<std::uint32_t>(rep.max_exec_us, m.control_exec_time);
      } else if constexpr (std::is_same_v<M, dbc::EcuStatus>) {
        on_status(k, m, tick);
      }
    });
    if (!r.accepted) ++out.host_rx_drops;
    if (r.accepted) relay_platoon_frame(k, f);
    if (r.accepted && r.iso_tp) {
      // Plans travel predecessor -> successor: this ECU's 0x602 is the successor's 0x600, and
      // the successor's flow control 0x601 goes back as the predecessor's 0x603.
      hal::CanFrame g = f;
      if (f.id == dbc::IsoTpPlanTx::kId && k + 1 < n) {
        g.id = dbc::IsoTpPlanRx::kId;
        isotp_out[k + 1].push_back(g);
        ++out.isotp_relayed;
      } else if (f.id == dbc::IsoTpPlanTx::kId && f.len > 0 && (f.data[0] & 0xF0U) == 0x10U) {
        // The last vehicle has no successor: the host answers its First Frame itself with
        // FC CTS, BS 0, STmin 0 (ISO 15765-2 §9.6.5), padded 0xCC, so its transfer completes;
        // in the FF's frame format (classic or CAN FD).
        hal::CanFrame fc;
        fc.id = dbc::IsoTpPlanTxFc::kId;
        fc.fd = f.fd;
        fc.fd_flags = f.fd_flags;
        fc.len = 8;
        const std::uint8_t bytes[8] = {0x30, 0x00, 0x00, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC};
        for (int b = 0; b < 8; ++b) fc.data[b] = bytes[b];
        isotp_out[k].push_back(fc);
      } else if (f.id == dbc::IsoTpPlanRxFc::kId && k > 0) {
        g.id = dbc::IsoTpPlanTxFc::kId;
        isotp_out[k - 1].push_back(g);
        ++out.isotp_relayed;
      }
    }
    if (done) {
      last_seen_ns[k] = mono_ns();
      exempt_until_ns[k] = 0;
      for (auto& st : out.stalls)
        if (st.node == static_cast<int>(k) + 1 && st.resumed_t_s >= 0.0 && st.back_t_s < 0.0) {
          st.back_t_s = sim_now(tick);
          st.missed_ticks = std::lround((st.back_t_s - st.t_s) / tick_s);
        }
    }
    return done;
  }

  // Platoon-aware leader plan (docs/platoon_leader.md): PlatoonRound goes on to the successor,
  // PlatoonReport back to the predecessor, bytes unchanged, in order with the plan's ISO-TP.
  void relay_platoon_frame(std::size_t k, const hal::CanFrame& f) {
    hal::CanFrame g = f;
    if (f.id == dbc::PlatoonRoundTx::kId && k + 1 < n) {
      g.id = dbc::PlatoonRoundRx::kId;
      isotp_out[k + 1].push_back(g);
    } else if (f.id == dbc::PlatoonReportTx::kId && k > 0) {
      g.id = dbc::PlatoonReportRx::kId;
      isotp_out[k - 1].push_back(g);
    }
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
    for (auto& r : out.restarts) {
      if (r.node != static_cast<int>(k) + 1 || !released) continue;
      if (r.first_status_t_s < 0) r.first_status_t_s = sim_now(tick);
      const bool controlled = m.mode == dbc::Mode::acc || m.mode == dbc::Mode::cacc ||
                              m.mode == dbc::Mode::dp_tracking;
      if (controlled && r.controlled_t_s < 0) r.controlled_t_s = sim_now(tick);
      if (m.mode == dbc::Mode::dp_tracking && r.plan_t_s < 0) r.plan_t_s = sim_now(tick);
    }
    if (released && mode != rep.mode) rep.modes.push_back({sim_now(tick), mode});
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
    const auto us = static_cast<std::uint64_t>(std::llround(static_cast<double>(seq) * tick_s * 1e6));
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
      for (const auto& b : relay.due(static_cast<int>(k), seq)) {
        put(k, b, tick);
        if (secoc && k > 0 && secoc->beacon_auth(k - 1, b, auth)) put(k, auth, tick);
      }
      for (const auto& f : isotp_out[k]) put(k, f, tick);
      isotp_out[k].clear();
      c.send(sync);
    }
    ++seq;
    if (hooks.after_send) hooks.after_send();
  }

  bool stop_requested() const { return cfg.stop_flag && cfg.stop_flag->load(); }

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
    const std::uint64_t deadline = mono_ns() + static_cast<std::uint64_t>(cfg.tick_timeout_s * 1e9);
    for (std::size_t k = 0; k < n; ++k) {
      while (!barrier[k].complete()) {
        const std::uint64_t now = mono_ns();
        if (now >= deadline) break;
        hal::CanFrame f;
        const auto slice = std::min<std::uint64_t>(kWaitSliceUs, (deadline - now) / 1000 + 1);
        if (ch[k]->receive(f, slice) == hal::Status::ok) {
          take(k, f);
          continue;
        }
        if (stop_requested()) return Failure{"interrupted (stop requested)", {}};
        if (hooks.check_nodes) {
          auto dead = hooks.check_nodes();
          if (!dead.empty()) return dead_failure(std::move(dead));
        }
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
    if (hooks.check_nodes) {  // a late node may in fact be a dead one: say so
      auto dead = hooks.check_nodes();
      if (!dead.empty()) return dead_failure(std::move(dead));
    }
    return Failure{fmt::format("ECU node(s) {} late: {}", node_list(late), late.front().why), late};
  }

  // Real time: sleep to the next absolute release, then take whatever the ECUs have sent.
  std::optional<Failure> gather_realtime(long tick) {
    const std::uint64_t deadline = rt_epoch_ns + static_cast<std::uint64_t>(seq) * static_cast<std::uint64_t>(tick_s * 1e9);
    if (mono_ns() > deadline) ++out.release.overruns;
    sleep_until_mono_ns(deadline);
    const double late_us = static_cast<double>(mono_ns() - deadline) / 1000.0;
    auto& rs = out.release;
    ++rs.ticks;
    late_sum_us += late_us;
    rs.max_late_us = std::max(rs.max_late_us, late_us);
    rs.mean_late_us = late_sum_us / static_cast<double>(rs.ticks);
    if (late_us > 1000.0) ++rs.late_over_1ms;
    take_held(tick);
    for (std::size_t k = 0; k < n; ++k) {
      hal::CanFrame f;
      while (ch[k]->receive(f, 0) == hal::Status::ok) (void)take_frame(k, f, tick);
    }
    if (stop_requested()) return Failure{"interrupted (stop requested)", {}};
    if (hooks.check_nodes) {
      auto dead = hooks.check_nodes();
      if (!dead.empty()) return dead_failure(std::move(dead));
    }
    const std::uint64_t now = mono_ns();
    const auto limit = static_cast<std::uint64_t>(cfg.heartbeat_timeout_s * 1e9);
    std::vector<NodeFailure> silent;
    for (std::size_t k = 0; k < n; ++k)
      if (static_cast<int>(k) + 1 != stalled_node && now >= exempt_until_ns[k] && now - last_seen_ns[k] > limit)
        silent.push_back({static_cast<int>(k) + 1, fmt::format("no EcuTickDone for {:.1f} s", cfg.heartbeat_timeout_s)});
    if (silent.empty()) return std::nullopt;
    return Failure{fmt::format("ECU node(s) {} silent: {}", node_list(silent), silent.front().why), silent};
  }

  static std::string node_list(const std::vector<NodeFailure>& v) {
    std::string r;
    for (const auto& f : v) r += fmt::format("{}{}", r.empty() ? "" : ", ", f.node);
    return r;
  }
  static Failure dead_failure(std::vector<NodeFailure> dead) {
    std::string msg = fmt::format("ECU node(s) {} stopped: ", node_list(dead));
    for (std::size_t i = 0; i < dead.size(); ++i) msg += fmt::format("{}node {} {}", i ? "; " : "", dead[i].node, dead[i].why);
    return Failure{msg, std::move(dead)};
  }

  std::optional<Failure> exchange(long tick, dbc::SimSyncCommand cmd) {
    if (released && tick == cfg.delay_sync_tick && cfg.delay_sync_s > 0.0) {
      const std::uint64_t until = mono_ns() + static_cast<std::uint64_t>(cfg.delay_sync_s * 1e9);
      sleep_until_mono_ns(until);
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
    p.wall_s = static_cast<double>(mono_ns() - start_ns) / 1e9;
    p.vehicles = static_cast<int>(n);
    for (const auto& l : s.lights) {
      int c = 0;
      for (std::size_t i = 0; i < n; ++i) c += world.state(i).s_m > l.position_m ? 1 : 0;
      p.past_light.push_back(c);
    }
    hooks.progress(p);
  }

  // An ECU power cycle the fault seam asks for, between ticks (the node then sees its first
  // SimSync as a fresh image: Run, mid-route).
  void restart_if_due(long tick) {
    const int node = faults->restart_due(sim_now(tick));
    if (node < 1 || node > static_cast<int>(n) || !hooks.restart_node) return;
    hooks.restart_node(node);
    // Real time: the new image needs its start-up time; it is not "silent" meanwhile.
    if (cfg.clock == ClockMode::realtime)
      exempt_until_ns[static_cast<std::size_t>(node - 1)] = mono_ns() + static_cast<std::uint64_t>(kRestartGraceS * 1e9);
    out.restarts.push_back({node, sim_now(tick), reports[static_cast<std::size_t>(node - 1)].mode, -1.0, -1.0, -1.0});
  }

  // An ECU stall the fault seam asks for (SIGSTOP now), and its end (SIGCONT once its real
  // time has passed), checked between ticks.
  void stall_if_due(long tick) {
    if (stalled_node == 0) {
      const int node = faults->stall_due(sim_now(tick));
      if (node < 1 || node > static_cast<int>(n) || !hooks.pause_node) return;
      hooks.pause_node(node, true);
      stalled_node = node;
      stall_start_ns = mono_ns();
      stall_end_ns = stall_start_ns + static_cast<std::uint64_t>(faults->stall_ms() * 1e6);
      StallRecord r;
      r.node = node;
      r.t_s = sim_now(tick);
      r.ms = faults->stall_ms();
      out.stalls.push_back(r);
      return;
    }
    const std::uint64_t now = mono_ns();
    if (now < stall_end_ns) return;
    hooks.pause_node(stalled_node, false);
    auto& r = out.stalls.back();
    r.stopped_ms = static_cast<double>(now - stall_start_ns) / 1e6;
    r.resumed_t_s = sim_now(tick);
    last_seen_ns[static_cast<std::size_t>(stalled_node - 1)] = now;  // a fresh heartbeat window from here
    stalled_node = 0;
  }

  // The driveline's command supervision (command_watchdog.hpp), before the plant step.
  void supervise_commands(long tick) {
    for (std::size_t k = 0; k < n; ++k)
      if (tick - last_cmd_tick[k] >= cmd_timeout_ticks) {
        commands[k] = kCommandLostDecelMps2;
        ++reports[k].command_lost_ticks;
      }
  }

  void fail(Failure f) {
    out.ok = false;
    out.error = std::move(f.error);
    out.failures = std::move(f.nodes);
  }

  HostOutcome run() {
    if (cfg.clock == ClockMode::realtime) out.release.sched_policy = apply_rt_priority(cfg.rt_priority);
    start_ns = mono_ns();
    wall_start_us = wall_clock_us();
    rt_epoch_ns = start_ns;
    std::fill(last_seen_ns.begin(), last_seen_ns.end(), start_ns);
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
    out.planning_wall_s = static_cast<double>(mono_ns() - start_ns) / 1e9;
    if (out.ok) {
      released = true;
      std::fill(last_cmd_tick.begin(), last_cmd_tick.end(), 0L);  // run ticks count from 0
      if (faults) faults->on_release();
      for (auto& r : reports) r.modes.push_back({0.0, r.mode});
      if (hooks.run_phase) hooks.run_phase(true);
      const auto ticks = static_cast<long>(std::ceil(s.route.t_max_s / tick_s));
      for (long k = 0; k < ticks; ++k) {
        if (stop_requested()) {
          fail({"interrupted (stop requested)", {}});
          break;
        }
        if (faults) {
          restart_if_due(k);
          stall_if_due(k);
        }
        if (auto t = trace_failure()) {
          fail(std::move(*t));
          break;
        }
        if (auto f = exchange(k, dbc::SimSyncCommand::run)) {
          fail(std::move(*f));
          break;
        }
        supervise_commands(k);
        world.step(k, commands);
        out.run_ticks = k + 1;
        report_progress(hold, world.result().simulated_s);
        if (world.all_finished()) break;
      }
      if (hooks.run_phase) hooks.run_phase(false);
    }
    if (stalled_node != 0) {  // the run ended during a stall: let the process go on to its Stop
      hooks.pause_node(stalled_node, false);
      out.stalls.back().stopped_ms = static_cast<double>(mono_ns() - stall_start_ns) / 1e6;
      stalled_node = 0;
    }
    // Stop every ECU (a dead one simply does not read it) and keep everything recorded.
    begin_trace_tick();
    for (auto& c : ch) c->send(sim_sync_frame(static_cast<std::uint32_t>(out.run_ticks), tick_s, dbc::SimSyncCommand::stop));
    if (hooks.after_send) hooks.after_send();
    if (trace) {
      trace->finish();
      if (out.ok)
        if (auto t = trace_failure()) fail(std::move(*t));
    }
    if (!cfg.trace_dir.empty())
      trace::write_trace_clock(cfg.trace_dir, {cfg.clock == ClockMode::lockstep, tick_s, out.hold_ticks, wall_start_us,
                                               wall_clock_us()});
    if (cfg.clock == ClockMode::realtime && cfg.rt_priority > 0) {
      const sched_param sp{};  // back to SCHED_OTHER for the result writing that follows
      (void)sched_setscheduler(0, SCHED_OTHER, &sp);
    }
    out.wall_s = static_cast<double>(mono_ns() - start_ns) / 1e9;
    out.ecus = reports;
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

// greenwave-attack: an attacker node on a greenwave channel (any bus URI), for the SecOC attack
// tests (docs/secoc.md "Attack tests"). It knows everything public — the DBC, the E2E CRC and
// counter, the frames it overhears — and, with --key-file/--sign-as, one vehicle's own key (an
// insider). Attacks:
//   forge-spat    SpatLightK with the phase inverted (green while the light is red, the time
//                 to change that of the last genuine one counted down by the Run ticks since:
//                 one consistent shifted plan), E2E-valid: its counter continues from the last genuine one
//                 overheard, frame by frame, so that a receiver without SecOC takes every forged
//                 frame in sequence and reads the next genuine one as out of sequence; with a
//                 SpatAuthK whose MAC it cannot compute (random) and a plausible freshness (the
//                 last overheard + 1).
//   replay-spat   records the first --record-pairs genuine SpatLightK + SpatAuthK pairs of each
//                 channel, then replays them oldest first, one pair per period: valid MACs from
//                 an earlier cycle. Counting pairs, not seconds, keeps the attack inside the run
//                 whatever its speed (lockstep runs go many times faster than real time).
//   forge-beacon  V2vBeaconRx claiming hard braking (u = a = −5 m/s²) as the predecessor, its
//                 counter continued as for forge-spat, signed with the key of --sign-as
//                 (another vehicle's key: a forged sender).
//   flood         SpatAuthK and V2vAuthRx with random MACs (and their PDUs), at every due
//                 time of the pace.
// Pace: --every-ticks N (the default, N = 1) attacks each channel once every N Run ticks it
// overhears there (bus time, run_clock.hpp): the same attack per simulated second whatever the
// wall speed of a lockstep run. --period-ms P attacks every P ms of wall time instead.
// It waits for each channel (--wait-s): for the file to exist and, on ubus, for the run's own
// two nodes (host and ECU) to have joined it — a node that joined before the ECU would be taken
// for it by the host's wait for its ECUs — then joins at once, during the planning phase. It
// attacks each channel from the first Run SimSync it overhears there (recording for replay
// starts at once), for --duration-s or until SIGTERM, and prints two lines:
//   attack <name>: sent N forged frames on C channel(s)
//   attack <name>: release heard on R of C channel(s) (H hold SimSyncs before it on the first); forged frames at run ticks A..B
// (the release is heard on a channel that carried Hold SimSyncs and then Run tick 0: the attack
// covers the whole run phase there; a channel that missed it is named with its first Run tick).
// Exit 0; 2 on bad arguments or a bus that cannot be opened.
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/e2e/e2e_profile.hpp"
#include "firmware/secoc/signer.hpp"
#include "hal/factory/can_port_factory.hpp"
#include "hal/ringbus/ubus.hpp"
#include "sim_host/attack/run_clock.hpp"
#include "sim_host/scenario/scenario_loader.hpp"
#include "sim_host/scenario/secoc_keys.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

double mono_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

struct Args {
  std::vector<std::string> buses;
  std::string attack;
  int light = 0;
  std::string key_file, sign_as;
  double period_ms = 0.0;      // > 0: wall-time pace (--period-ms)
  std::uint32_t every_ticks = 1;  // bus-time pace (--every-ticks), the default
  bool every_ticks_given = false;
  double duration_s = 1e9;
  double wait_s = 30.0;
  int record_pairs = 20;  // 2 s of SPaT at its 10 Hz cycle
  bool record_pairs_given = false;
  std::uint64_t seed = 1;
};

const char* kUsage =
    "usage: greenwave-attack --bus URI [--bus URI ...] --attack forge-spat|replay-spat|forge-beacon|flood\n"
    "       [--light K] [--key-file F --sign-as ecuNN] [--every-ticks N | --period-ms P] [--duration-s S] [--wait-s W]\n"
    "       [--record-pairs N] [--seed N]";

// One channel as the attacker sees it: the last frames overheard and what it recorded.
struct Channel {
  explicit Channel(std::uint32_t every_ticks) : clock(every_ticks) {}
  std::unique_ptr<gw::hal::CanPort> port;
  std::string uri;
  gw::sim::RunClock clock;
  gw::hal::CanFrame last_spat{}, last_spat_auth{}, last_beacon{}, last_beacon_auth{};
  bool have_spat = false, have_spat_auth = false, have_beacon = false, have_beacon_auth = false;
  std::uint8_t spat_counter = 0, beacon_counter = 0;  // E2E counter of the next forged frame
  std::uint32_t spat_tick = 0;  // the Run tick of last_spat (the host sends it before that tick's SimSync)
  std::deque<std::pair<gw::hal::CanFrame, gw::hal::CanFrame>> recorded;  // replay: (SpatLightK, SpatAuthK)
  gw::hal::CanFrame pending_spat{};
  bool pending = false;
  bool due = false;  // attack this channel in this round
};

std::uint8_t next_counter(std::uint8_t counter) {
  return static_cast<std::uint8_t>((counter + 1U) % gw::fw::kE2eCounterModulo);
}

// A ubus channel is there to join once its ring exists and the run's host and ECU have opened
// it; any other bus URI once it opens.
bool ready_to_join(const std::string& uri) {
  if (uri.rfind("ubus:", 0) != 0) return true;
  return gw::hal::ubus_ports_opened(uri.substr(5)) >= 2;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  std::vector<std::string> v(argv + 1, argv + argc);
  auto bad = [](const std::string& m) {
    std::fprintf(stderr, "greenwave-attack: %s\n%s\n", m.c_str(), kUsage);
    return 2;
  };
  try {
    for (std::size_t i = 0; i < v.size(); ++i) {
      auto val = [&]() -> std::string {
        if (i + 1 >= v.size()) throw std::invalid_argument(v[i] + " needs a value");
        return v[++i];
      };
      if (v[i] == "--bus") a.buses.push_back(val());
      else if (v[i] == "--attack") a.attack = val();
      else if (v[i] == "--light") a.light = std::stoi(val());
      else if (v[i] == "--key-file") a.key_file = val();
      else if (v[i] == "--sign-as") a.sign_as = val();
      else if (v[i] == "--period-ms") a.period_ms = std::stod(val());
      else if (v[i] == "--every-ticks") {
        const long n = std::stol(val());
        if (n < 1 || n > 1000000) throw std::invalid_argument("--every-ticks must be 1..1000000");
        a.every_ticks = static_cast<std::uint32_t>(n), a.every_ticks_given = true;
      }
      else if (v[i] == "--duration-s") a.duration_s = std::stod(val());
      else if (v[i] == "--wait-s") a.wait_s = std::stod(val());
      else if (v[i] == "--record-pairs") a.record_pairs = std::stoi(val()), a.record_pairs_given = true;
      else if (v[i] == "--seed") a.seed = std::stoull(val());
      else if (v[i] == "--help" || v[i] == "-h") {
        std::printf("%s\n", kUsage);
        return 0;
      } else throw std::invalid_argument("unknown option '" + v[i] + "'");
    }
  } catch (const std::exception& e) {
    return bad(e.what());
  }
  if (a.buses.empty()) return bad("--bus is required");
  if (a.attack != "forge-spat" && a.attack != "replay-spat" && a.attack != "forge-beacon" && a.attack != "flood")
    return bad(fmt::format("--attack '{}': expected forge-spat, replay-spat, forge-beacon or flood", a.attack));
  if (a.light < 0 || a.light >= static_cast<int>(gw::dbc::kSpatLightCount))
    return bad(fmt::format("--light {}: lights are 0..{}", a.light, gw::dbc::kSpatLightCount - 1));
  const bool wall_pace = std::find(v.begin(), v.end(), "--period-ms") != v.end();
  if (wall_pace && !(a.period_ms > 0.0)) return bad("--period-ms must be > 0");
  if (wall_pace && a.every_ticks_given) return bad("--every-ticks and --period-ms are two paces: give one");
  if (a.record_pairs < 1) return bad("--record-pairs must be >= 1");
  if (a.record_pairs_given && a.attack != "replay-spat")
    return bad("--record-pairs applies to --attack replay-spat only");
  if (!a.sign_as.empty() && a.attack != "forge-beacon") return bad("--sign-as applies to --attack forge-beacon only");
  if (a.sign_as.empty() != a.key_file.empty()) return bad("--key-file and --sign-as go together");
  gw::fw::secoc::Signer insider;
  if (!a.sign_as.empty()) {
    try {
      const auto keys = gw::sim::load_secoc_keys(a.key_file);
      const auto it = keys.keys.find(a.sign_as);
      if (it == keys.keys.end()) return bad(fmt::format("--sign-as {}: no such key in {}", a.sign_as, a.key_file));
      if (!insider.init(it->second)) return bad("mbedTLS refused the key");
    } catch (const std::exception& e) {
      return bad(e.what());
    }
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  // ubus channels exist once the run created them and its ECU joined: wait, then join (as a
  // late vcan listener), polling every millisecond so as to be there well before the release.
  std::vector<Channel> ch;
  const double t0 = mono_s();
  for (const auto& uri : a.buses) {
    Channel c(a.every_ticks);
    c.uri = uri;
    std::string err;
    bool exists = false;
    for (;;) {
      exists = uri.rfind("ubus:", 0) != 0 || access(gw::hal::ubus_path(uri.substr(5)).c_str(), F_OK) == 0;
      if (exists && ready_to_join(uri)) c.port = gw::hal::open_can_port(uri, err);
      if (c.port || mono_s() - t0 > a.wait_s || g_stop.load()) break;
      usleep(1000);
    }
    if (!c.port)
      return bad(fmt::format("--bus {}: {}", uri,
                             !err.empty() ? err
                             : exists     ? "the run's host and ECU did not join the channel"
                                          : "channel did not appear"));
    ch.push_back(std::move(c));
  }

  std::mt19937_64 rng(a.seed);
  const std::uint32_t spat_id = gw::dbc::kSpatLightIds[static_cast<std::size_t>(a.light)];
  const std::uint32_t spat_auth_id = gw::dbc::kSpatAuthIds[static_cast<std::size_t>(a.light)];
  const std::uint16_t spat_data_id = gw::dbc::kMessages[gw::dbc::kSpatLightIndices[static_cast<std::size_t>(a.light)]].e2e_data_id;
  gw::fw::secoc::FreshnessCounter insider_fv;
  std::uint64_t sent = 0;
  bool sent_any = false;
  std::uint32_t first_tick = 0, last_tick = 0;  // run ticks of the first and the last forged frame
  const double start = mono_s();
  double next_send = start;
  auto send = [&](Channel& c, const gw::hal::CanFrame& f) {
    if (c.port->send(f) != gw::hal::Status::ok) return;
    ++sent;
    const std::uint32_t t = c.clock.tick();
    if (!sent_any || t < first_tick) first_tick = t;
    if (!sent_any || t > last_tick) last_tick = t;
    sent_any = true;
  };
  auto auth_frame = [&](std::uint32_t id, const gw::hal::CanFrame& pdu, std::uint32_t freshness) {
    gw::dbc::V2vAuthRx m;  // every cryptographic PDU has this layout
    m.link = gw::fw::e2e_counter_of(pdu.data);
    m.freshness = freshness & gw::fw::secoc::kFreshnessTxMask;
    m.mac = static_cast<std::uint32_t>(rng());
    gw::hal::CanFrame f;
    f.id = id;
    f.len = gw::dbc::V2vAuthRx::kDlc;
    (void)gw::dbc::pack(m, f.data);
    return f;
  };
  auto freshness_of = [](const gw::hal::CanFrame& auth) {
    gw::dbc::V2vAuthRx m;
    return gw::dbc::unpack(auth.data, auth.len, m) == gw::dbc::Status::ok ? m.freshness : 0U;
  };

  // Replay: every channel replays once it holds --record-pairs pairs (replaying rotates the
  // queue, so it keeps them).
  auto recorded_all = [&a](const Channel& c) { return c.recorded.size() >= static_cast<std::size_t>(a.record_pairs); };
  while (!g_stop.load() && mono_s() - start < a.duration_s) {
    // Overhear.
    for (auto& c : ch) {
      gw::hal::CanFrame f;
      while (c.port->receive(f, 0) == gw::hal::Status::ok) {
        gw::dbc::SimSync sync;
        if (f.id == gw::dbc::SimSync::kId && gw::dbc::unpack(f.data, f.len, sync) == gw::dbc::Status::ok)
          c.clock.on_sync(sync);
        if (f.id == spat_id) {
          c.last_spat = f, c.have_spat = true;
          c.spat_counter = next_counter(gw::fw::e2e_counter_of(f.data));
          c.spat_tick = c.clock.running() ? c.clock.tick() + 1U : 0U;
          c.pending_spat = f, c.pending = true;
        } else if (f.id == spat_auth_id) {
          c.last_spat_auth = f, c.have_spat_auth = true;
          if (c.pending && a.attack == "replay-spat" && !recorded_all(c)) c.recorded.emplace_back(c.pending_spat, f);
          c.pending = false;
        } else if (f.id == gw::dbc::V2vBeaconRx::kId) {
          c.last_beacon = f, c.have_beacon = true;
          c.beacon_counter = next_counter(gw::fw::e2e_counter_of(f.data));
        } else if (f.id == gw::dbc::V2vAuthRx::kId) {
          c.last_beacon_auth = f, c.have_beacon_auth = true;
        }
      }
    }
    // Which channels are due: each by its own Run ticks, or all together by the wall clock
    // (from the first channel's release on).
    bool any_due = false;
    if (wall_pace) {
      const double now = mono_s();
      if (!ch.front().clock.running()) next_send = now;
      any_due = ch.front().clock.running() && now >= next_send;
      if (any_due) next_send += a.period_ms / 1000.0;
      for (auto& c : ch) c.due = any_due && c.clock.running();
    } else {
      for (auto& c : ch) any_due = (c.due = c.clock.take_due()) || any_due;
    }
    if (!any_due) {
      usleep(200);
      continue;
    }
    for (auto& c : ch) {
      if (!c.due) continue;
      if (a.attack == "forge-spat" && c.have_spat) {
        gw::dbc::SpatLight0 m;
        gw::hal::CanFrame f = c.last_spat;
        if (gw::dbc::unpack(f.data, f.len, m) != gw::dbc::Status::ok) continue;
        // The phase inverted, the time to change kept: red reads as green, and the forged
        // frames describe one consistent signal plan (shifted by the green duration), which a
        // receiver would confirm sample after sample.
        m.phase = m.phase == gw::dbc::Phase::red ? gw::dbc::Phase::green
                                                            : gw::dbc::Phase::red;
        // Dated as the ECU will date it: it reads this frame in the tick after the one just
        // overheard. A phase change due by then waits for the next genuine SPaT.
        const double elapsed_s = static_cast<double>(c.clock.tick() + 1U - c.spat_tick) * c.clock.period_s();
        if (m.time_to_change < elapsed_s) continue;
        m.time_to_change -= elapsed_s;
        f.id = spat_id;
        if (gw::dbc::pack(m, f.data) != gw::dbc::Status::ok) continue;
        (void)gw::fw::e2e_protect(spat_data_id, c.spat_counter, f.data, f.len);
        c.spat_counter = next_counter(c.spat_counter);
        send(c, f);
        send(c, auth_frame(spat_auth_id, f, freshness_of(c.last_spat_auth) + 1U));
      } else if (a.attack == "replay-spat" && recorded_all(c)) {
        const auto pair = c.recorded.front();
        c.recorded.pop_front();
        c.recorded.push_back(pair);  // round and round: every recorded pair again and again
        send(c, pair.first);
        send(c, pair.second);
      } else if (a.attack == "forge-beacon" && c.have_beacon) {
        gw::dbc::V2vBeaconRx m;
        gw::hal::CanFrame f = c.last_beacon;
        if (gw::dbc::unpack(f.data, f.len, m) != gw::dbc::Status::ok) continue;
        m.input = -5.0;  // "I am braking as hard as I can"
        m.accel = -5.0;
        if (gw::dbc::pack(m, f.data) != gw::dbc::Status::ok) continue;
        (void)gw::fw::e2e_protect(gw::dbc::V2vBeaconRx::kE2eDataId, c.beacon_counter, f.data, f.len);
        c.beacon_counter = next_counter(c.beacon_counter);
        const std::uint32_t fresh = freshness_of(c.last_beacon_auth) + 1U;
        gw::hal::CanFrame auth = auth_frame(gw::dbc::V2vAuthRx::kId, f, fresh);
        if (insider.ready()) {
          // A valid MAC — under the wrong vehicle's key. The freshness is the genuine one's next.
          const std::uint32_t anchor = fresh;
          (void)insider.sign<gw::dbc::V2vAuthRx>(f, gw::dbc::V2vBeaconRx::kE2eDataId, insider_fv, anchor,
                                                 gw::dbc::V2vAuthRx::kId, auth);
        }
        send(c, f);
        send(c, auth);
      } else if (a.attack == "flood") {
        if (c.have_spat) {
          send(c, c.last_spat);
          send(c, auth_frame(spat_auth_id, c.last_spat, static_cast<std::uint32_t>(rng())));
        }
        if (c.have_beacon) {
          send(c, c.last_beacon);
          send(c, auth_frame(gw::dbc::V2vAuthRx::kId, c.last_beacon, static_cast<std::uint32_t>(rng())));
        }
      }
    }
  }
  std::printf("attack %s: sent %llu forged frames on %zu channel(s)\n", a.attack.c_str(),
              static_cast<unsigned long long>(sent), ch.size());
  std::size_t heard = 0;
  std::string missed;
  for (const auto& c : ch) {
    if (c.clock.heard_release()) {
      ++heard;
    } else {
      missed += fmt::format("; release missed on {} ({})", c.uri,
                            c.clock.running() ? fmt::format("first Run tick heard {}", c.clock.first_run_tick())
                                              : std::string("no Run tick heard"));
    }
  }
  std::printf("attack %s: release heard on %zu of %zu channel(s) (%llu hold SimSyncs before it on the first); %s%s\n",
              a.attack.c_str(), heard, ch.size(), static_cast<unsigned long long>(ch.front().clock.hold_syncs()),
              sent_any ? fmt::format("forged frames at run ticks {}..{}", first_tick, last_tick).c_str()
                       : "no forged frame sent",
              missed.c_str());
  return 0;
}

// greenwave-attack: an attacker node on a greenwave channel (any bus URI), for the SecOC attack
// tests (docs/secoc.md "Attack tests"). It knows everything public — the DBC, the E2E CRC and
// counter, the frames it overhears — and, with --key-file/--sign-as, one vehicle's own key (an
// insider). Attacks:
//   forge-spat    SpatLightK with the phase inverted (green while the light is red, the time
//                 to change kept), E2E-valid with the next counter, with a SpatAuthK whose MAC it
//                 cannot compute (random) and a plausible freshness (the last overheard + 1).
//   replay-spat   records the first --record-pairs genuine SpatLightK + SpatAuthK pairs of each
//                 channel, then replays them oldest first, one pair per period: valid MACs from
//                 an earlier cycle. Counting pairs, not seconds, keeps the attack inside the run
//                 whatever its speed (lockstep runs go many times faster than real time).
//   forge-beacon  V2vBeaconRx claiming hard braking (u = a = −5 m/s²) as the predecessor,
//                 signed with the key of --sign-as (another vehicle's key: a forged sender).
//   flood         SpatAuthK and V2vAuthRx with random MACs (and their PDUs), as fast as
//                 --period-ms allows.
// It waits for the channels to exist (--wait-s) and attacks from the first Run SimSync it
// overhears (the platoon is moving; recording for replay starts at once), for --duration-s or
// until SIGTERM,
// and prints what it sent as one line: `attack <name>: sent N forged frames on C channel(s)`.
// Exit 0; 2 on bad arguments or a bus that cannot be opened.
#include <signal.h>
#include <time.h>
#include <unistd.h>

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
  double period_ms = 5.0;
  double duration_s = 1e9;
  double wait_s = 30.0;
  int record_pairs = 20;  // 2 s of SPaT at its 10 Hz cycle
  bool record_pairs_given = false;
  std::uint64_t seed = 1;
};

const char* kUsage =
    "usage: greenwave-attack --bus URI [--bus URI ...] --attack forge-spat|replay-spat|forge-beacon|flood\n"
    "       [--light K] [--key-file F --sign-as ecuNN] [--period-ms P] [--duration-s S] [--wait-s W]\n"
    "       [--record-pairs N] [--seed N]";

// One channel as the attacker sees it: the last frames overheard and what it recorded.
struct Channel {
  std::unique_ptr<gw::hal::CanPort> port;
  std::string uri;
  gw::hal::CanFrame last_spat{}, last_spat_auth{}, last_beacon{}, last_beacon_auth{};
  bool have_spat = false, have_spat_auth = false, have_beacon = false, have_beacon_auth = false;
  std::deque<std::pair<gw::hal::CanFrame, gw::hal::CanFrame>> recorded;  // replay: (SpatLightK, SpatAuthK)
  gw::hal::CanFrame pending_spat{};
  bool pending = false;
};

std::uint8_t next_counter(const gw::hal::CanFrame& f) {
  return static_cast<std::uint8_t>((gw::fw::e2e_counter_of(f.data) + 1U) % gw::fw::kE2eCounterModulo);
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
  if (!(a.period_ms > 0.0)) return bad("--period-ms must be > 0");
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

  // ubus channels exist once the run created them: wait, then join (as a late vcan listener).
  std::vector<Channel> ch;
  const double t0 = mono_s();
  for (const auto& uri : a.buses) {
    Channel c;
    c.uri = uri;
    std::string err;
    for (;;) {
      const bool exists = uri.rfind("ubus:", 0) != 0 || access(gw::hal::ubus_path(uri.substr(5)).c_str(), F_OK) == 0;
      if (exists) c.port = gw::hal::open_can_port(uri, err);
      if (c.port || mono_s() - t0 > a.wait_s || g_stop.load()) break;
      usleep(20000);
    }
    if (!c.port) return bad(fmt::format("--bus {}: {}", uri, err.empty() ? "channel did not appear" : err));
    ch.push_back(std::move(c));
  }

  std::mt19937_64 rng(a.seed);
  const std::uint32_t spat_id = gw::dbc::kSpatLightIds[static_cast<std::size_t>(a.light)];
  const std::uint32_t spat_auth_id = gw::dbc::kSpatAuthIds[static_cast<std::size_t>(a.light)];
  const std::uint16_t spat_data_id = gw::dbc::kMessages[gw::dbc::kSpatLightIndices[static_cast<std::size_t>(a.light)]].e2e_data_id;
  gw::fw::secoc::FreshnessCounter insider_fv;
  std::uint64_t sent = 0;
  const double start = mono_s();
  double next_send = start;
  auto send = [&](Channel& c, const gw::hal::CanFrame& f) {
    if (c.port->send(f) == gw::hal::Status::ok) ++sent;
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
  bool running = false;
  while (!g_stop.load() && mono_s() - start < a.duration_s) {
    // Overhear.
    for (auto& c : ch) {
      gw::hal::CanFrame f;
      while (c.port->receive(f, 0) == gw::hal::Status::ok) {
        gw::dbc::SimSync sync;
        if (!running && f.id == gw::dbc::SimSync::kId && gw::dbc::unpack(f.data, f.len, sync) == gw::dbc::Status::ok &&
            sync.command == gw::dbc::SimSyncCommand::run) {
          running = true;
        }
        if (f.id == spat_id) {
          c.last_spat = f, c.have_spat = true;
          c.pending_spat = f, c.pending = true;
        } else if (f.id == spat_auth_id) {
          c.last_spat_auth = f, c.have_spat_auth = true;
          if (c.pending && a.attack == "replay-spat" && !recorded_all(c)) c.recorded.emplace_back(c.pending_spat, f);
          c.pending = false;
        } else if (f.id == gw::dbc::V2vBeaconRx::kId) {
          c.last_beacon = f, c.have_beacon = true;
        } else if (f.id == gw::dbc::V2vAuthRx::kId) {
          c.last_beacon_auth = f, c.have_beacon_auth = true;
        }
      }
    }
    const double now = mono_s();
    if (!running) next_send = now;
    if (!running || now < next_send) {
      usleep(200);
      continue;
    }
    next_send += a.period_ms / 1000.0;
    for (auto& c : ch) {
      if (a.attack == "forge-spat" && c.have_spat) {
        gw::dbc::SpatLight0 m;
        gw::hal::CanFrame f = c.last_spat;
        if (gw::dbc::unpack(f.data, f.len, m) != gw::dbc::Status::ok) continue;
        // The phase inverted, the time to change kept: red reads as green, and the forged
        // frames describe one consistent signal plan (shifted by the green duration), which a
        // receiver would confirm sample after sample.
        m.phase = m.phase == gw::dbc::Phase::red ? gw::dbc::Phase::green
                                                            : gw::dbc::Phase::red;
        f.id = spat_id;
        if (gw::dbc::pack(m, f.data) != gw::dbc::Status::ok) continue;
        (void)gw::fw::e2e_protect(spat_data_id, next_counter(c.last_spat), f.data, f.len);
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
        (void)gw::fw::e2e_protect(gw::dbc::V2vBeaconRx::kE2eDataId, next_counter(c.last_beacon), f.data, f.len);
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
  return 0;
}

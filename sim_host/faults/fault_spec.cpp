#include "sim_host/faults/fault_spec.hpp"

#include <cmath>
#include <cstdlib>
#include <functional>
#include <vector>

#include <fmt/format.h>

#include "can_dbc/greenwave_dbc.hpp"

namespace gw::sim {

namespace {

bool parse_double(const std::string& v, double& out) {
  if (v.empty()) return false;
  char* end = nullptr;
  out = std::strtod(v.c_str(), &end);
  return end == v.c_str() + v.size() && std::isfinite(out);
}

bool parse_int(const std::string& v, long& out) {
  if (v.empty()) return false;
  char* end = nullptr;
  out = std::strtol(v.c_str(), &end, 0);  // 0x… accepted
  return end == v.c_str() + v.size();
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> parts;
  std::size_t b = 0;
  for (;;) {
    const auto e = s.find(sep, b);
    parts.push_back(s.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return parts;
}

using Setter = std::function<std::string(FaultSpec&, const std::string&)>;  // "" = ok, else what is wrong

Setter prob(std::function<double&(FaultSpec&)> field) {
  return [field](FaultSpec& s, const std::string& v) -> std::string {
    double d = 0.0;
    if (!parse_double(v, d) || d < 0.0 || d > 1.0) return "expects a probability in [0, 1]";
    field(s) = d;
    return {};
  };
}

Setter both_prob(double CanFaultRates::*m) {
  return [m](FaultSpec& s, const std::string& v) -> std::string {
    double d = 0.0;
    if (!parse_double(v, d) || d < 0.0 || d > 1.0) return "expects a probability in [0, 1]";
    s.down.*m = d;
    s.up.*m = d;
    return {};
  };
}

Setter nonneg(std::function<double&(FaultSpec&)> field) {
  return [field](FaultSpec& s, const std::string& v) -> std::string {
    double d = 0.0;
    if (!parse_double(v, d) || d < 0.0) return "expects a number >= 0";
    field(s) = d;
    return {};
  };
}

Setter opt_nonneg(std::function<std::optional<double>&(FaultSpec&)> field, double max = 1e300,
                  const char* what = "expects a number >= 0") {
  return [field, max, what](FaultSpec& s, const std::string& v) -> std::string {
    double d = 0.0;
    if (!parse_double(v, d) || d < 0.0 || d > max) return what;
    field(s) = d;
    return {};
  };
}

Setter integer(std::function<int&(FaultSpec&)> field, long lo, long hi) {
  return [field, lo, hi](FaultSpec& s, const std::string& v) -> std::string {
    long i = 0;
    if (!parse_int(v, i) || i < lo || i > hi) return fmt::format("expects an integer in [{}, {}]", lo, hi);
    field(s) = static_cast<int>(i);
    return {};
  };
}

// A signal phase duration the SPaT frame can carry: (0, DBC max].
Setter duration(std::function<double&(FaultSpec&)> field) {
  return [field](FaultSpec& s, const std::string& v) -> std::string {
    double d = 0.0;
    if (!parse_double(v, d) || d <= 0.0 || d > dbc::SpatLight0::kGreenDurationMax)
      return fmt::format("expects a duration in (0, {}] s (the SPaT frame's range)", dbc::SpatLight0::kGreenDurationMax);
    field(s) = d;
    return {};
  };
}

// "<node>@<t_s>": a 1-based node and a simulated time.
Setter node_at(std::function<int&(FaultSpec&)> node_field, std::function<double&(FaultSpec&)> t_field) {
  return [node_field, t_field](FaultSpec& s, const std::string& v) -> std::string {
    const auto at = v.find('@');
    long node = 0;
    double t = 0.0;
    if (at == std::string::npos || !parse_int(v.substr(0, at), node) || node < 1 || node > 255 ||
        !parse_double(v.substr(at + 1), t) || t < 0.0)
      return "expects <node>@<t_s> (node >= 1, t >= 0)";
    node_field(s) = static_cast<int>(node);
    t_field(s) = t;
    return {};
  };
}

std::string parse_window(const std::string& v, FaultWindow& w) {
  const auto p = split(v, ':');
  double a = 0.0, b = 0.0;
  if (p.size() != 2 || !parse_double(p[0], a) || !parse_double(p[1], b) || a < 0.0 || b <= a)
    return "expects <start_s>:<end_s> with 0 <= start < end";
  w = {a, b};
  return {};
}

Setter window(std::function<FaultWindow&(FaultSpec&)> field) {
  return [field](FaultSpec& s, const std::string& v) { return parse_window(v, field(s)); };
}

struct Key {
  const char* name;
  Setter set;
};

const std::vector<Key>& keys() {
  static const std::vector<Key> k = {
      {"can.drop", both_prob(&CanFaultRates::drop)},
      {"can.dup", both_prob(&CanFaultRates::dup)},
      {"can.delay", both_prob(&CanFaultRates::delay)},
      {"can.flip", both_prob(&CanFaultRates::flip)},
      {"can.crc", both_prob(&CanFaultRates::crc)},
      {"can.counter", both_prob(&CanFaultRates::counter)},
      {"can.down.drop", prob([](FaultSpec& s) -> double& { return s.down.drop; })},
      {"can.down.dup", prob([](FaultSpec& s) -> double& { return s.down.dup; })},
      {"can.down.delay", prob([](FaultSpec& s) -> double& { return s.down.delay; })},
      {"can.down.flip", prob([](FaultSpec& s) -> double& { return s.down.flip; })},
      {"can.down.crc", prob([](FaultSpec& s) -> double& { return s.down.crc; })},
      {"can.down.counter", prob([](FaultSpec& s) -> double& { return s.down.counter; })},
      {"can.up.drop", prob([](FaultSpec& s) -> double& { return s.up.drop; })},
      {"can.up.dup", prob([](FaultSpec& s) -> double& { return s.up.dup; })},
      {"can.up.delay", prob([](FaultSpec& s) -> double& { return s.up.delay; })},
      {"can.up.flip", prob([](FaultSpec& s) -> double& { return s.up.flip; })},
      {"can.up.crc", prob([](FaultSpec& s) -> double& { return s.up.crc; })},
      {"can.up.counter", prob([](FaultSpec& s) -> double& { return s.up.counter; })},
      {"can.delay_ticks", integer([](FaultSpec& s) -> int& { return s.can_delay_ticks; }, 1, 1000)},
      {"can.channel", integer([](FaultSpec& s) -> int& { return s.can_channel; }, 0, 255)},
      {"can.babble", window([](FaultSpec& s) -> FaultWindow& { return s.babble; })},
      {"can.babble_id",
       [](FaultSpec& s, const std::string& v) -> std::string {
         long i = 0;
         if (!parse_int(v, i) || i < 0 || i > 0x7FF) return "expects an 11-bit identifier (0..0x7FF)";
         s.babble_id = static_cast<std::uint32_t>(i);
         return {};
       }},
      {"can.babble_per_tick", integer([](FaultSpec& s) -> int& { return s.babble_per_tick; }, 1, 256)},
      {"can.babble_channel", integer([](FaultSpec& s) -> int& { return s.babble_channel; }, 0, 255)},
      {"can.silence", window([](FaultSpec& s) -> FaultWindow& { return s.silence; })},
      {"can.silence_channel", integer([](FaultSpec& s) -> int& { return s.silence_channel; }, 0, 255)},
      {"v2v.loss", opt_nonneg([](FaultSpec& s) -> std::optional<double>& { return s.v2v_loss; }, 1.0,
                              "expects a probability in [0, 1]")},
      {"v2v.latency_ms", opt_nonneg([](FaultSpec& s) -> std::optional<double>& { return s.v2v_latency_ms; })},
      {"v2v.jitter_ms", opt_nonneg([](FaultSpec& s) -> std::optional<double>& { return s.v2v_jitter_ms; })},
      {"v2v.outage",
       [](FaultSpec& s, const std::string& v) -> std::string {
         FaultWindow w;
         auto e = parse_window(v, w);
         if (e.empty()) s.v2v_outage = w;
         return e;
       }},
      {"v2v.ge",
       [](FaultSpec& s, const std::string& v) -> std::string {
         const auto p = split(v, ':');
         double a = 0, b = 0, c = 0;
         if (p.size() != 3 || !parse_double(p[0], a) || !parse_double(p[1], b) || !parse_double(p[2], c) || a < 0 ||
             a > 1 || b <= 0 || b > 1 || c < 0 || c > 1)
           return "expects <p_good_to_bad>:<p_bad_to_good>:<loss_in_bad> (probabilities, p_bad_to_good > 0)";
         s.ge_p_gb = a;
         s.ge_p_bg = b;
         s.ge_loss_bad = c;
         return {};
       }},
      {"v2v.reorder", prob([](FaultSpec& s) -> double& { return s.v2v_reorder; })},
      {"v2v.stale", prob([](FaultSpec& s) -> double& { return s.v2v_stale; })},
      {"v2v.stale_age", integer([](FaultSpec& s) -> int& { return s.v2v_stale_age; }, 1, 14)},
      {"spat.loss", prob([](FaultSpec& s) -> double& { return s.spat_loss; })},
      {"spat.outage", window([](FaultSpec& s) -> FaultWindow& { return s.spat_outage; })},
      {"spat.change_t", nonneg([](FaultSpec& s) -> double& { return s.spat_change.t_s; })},
      {"spat.change_light", integer([](FaultSpec& s) -> int& { return s.spat_change.light; }, 0, 255)},
      {"spat.change_shift_s",
       [](FaultSpec& s, const std::string& v) -> std::string {
         double d = 0.0;
         if (!parse_double(v, d)) return "expects a number of seconds";
         s.spat_change.shift_s = d;
         return {};
       }},
      {"spat.change_green_s", duration([](FaultSpec& s) -> double& { return s.spat_change.green_s; })},
      {"spat.change_red_s", duration([](FaultSpec& s) -> double& { return s.spat_change.red_s; })},
      {"radar.dropout", prob([](FaultSpec& s) -> double& { return s.radar_dropout; })},
      {"radar.outage", window([](FaultSpec& s) -> FaultWindow& { return s.radar_outage; })},
      {"radar.noise_m", nonneg([](FaultSpec& s) -> double& { return s.radar_noise_m; })},
      {"radar.channel", integer([](FaultSpec& s) -> int& { return s.radar_channel; }, 0, 255)},
      {"ecu.restart", node_at([](FaultSpec& s) -> int& { return s.restart_node; },
                              [](FaultSpec& s) -> double& { return s.restart_t_s; })},
      {"ecu.stall", node_at([](FaultSpec& s) -> int& { return s.stall_node; },
                            [](FaultSpec& s) -> double& { return s.stall_t_s; })},
      {"ecu.stall_ms",
       [](FaultSpec& s, const std::string& v) -> std::string {
         double d = 0.0;
         if (!parse_double(v, d) || d <= 0.0 || d > 60000.0) return "expects a stall in (0, 60000] ms";
         s.stall_ms = d;
         return {};
       }},
      {"plan.drop_ff", integer([](FaultSpec& s) -> int& { return s.plan_drop_ff; }, 0, 1000)},
      {"plan.drop_fc", integer([](FaultSpec& s) -> int& { return s.plan_drop_fc; }, 0, 1000)},
  };
  return k;
}

}  // namespace

const char* fault_spec_keys() {
  static const std::string names = [] {
    std::string r;
    for (const auto& k : keys()) r += fmt::format("{}{}", r.empty() ? "" : ", ", k.name);
    return r;
  }();
  return names.c_str();
}

std::optional<FaultSpec> parse_fault_spec(const std::string& text, std::string& error) {
  FaultSpec s;
  if (text.empty()) return s;
  int index = 0;
  for (const auto& item : split(text, ',')) {
    ++index;
    const auto eq = item.find('=');
    if (item.empty() || eq == std::string::npos) {
      error = fmt::format("--faults item {} '{}': expected key=value", index, item);
      return std::nullopt;
    }
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    const Key* k = nullptr;
    for (const auto& c : keys())
      if (key == c.name) k = &c;
    if (k == nullptr) {
      error = fmt::format("--faults item {}: unknown key '{}' (known: {})", index, key, fault_spec_keys());
      return std::nullopt;
    }
    if (auto e = k->set(s, value); !e.empty()) {
      error = fmt::format("--faults {}='{}': {}", key, value, e);
      return std::nullopt;
    }
  }
  const LightChange& c = s.spat_change;
  const LightChange none;
  if (!c.active() && (c.light != none.light || c.shift_s != none.shift_s || c.green_s != none.green_s ||
                      c.red_s != none.red_s)) {
    error = "--faults spat.change_light / _shift_s / _green_s / _red_s need spat.change_t (when the program changes)";
    return std::nullopt;
  }
  if (s.stall_node == 0 && s.stall_ms != FaultSpec{}.stall_ms) {
    error = "--faults ecu.stall_ms needs ecu.stall=<node>@<t_s>";
    return std::nullopt;
  }
  if (c.active() && c.shift_s == 0.0 && c.green_s == 0.0 && c.red_s == 0.0) {
    error = "--faults spat.change_t: give what changes (spat.change_shift_s, spat.change_green_s or spat.change_red_s)";
    return std::nullopt;
  }
  return s;
}

std::string to_text(const FaultSpec& s) {
  std::vector<std::string> items;
  auto num = [&](const char* k, double v, double def) {
    if (v != def) items.push_back(fmt::format("{}={}", k, v));
  };
  auto inum = [&](const char* k, long v, long def) {
    if (v != def) items.push_back(fmt::format("{}={}", k, v));
  };
  auto win = [&](const char* k, const FaultWindow& w) {
    if (w.active()) items.push_back(fmt::format("{}={}:{}", k, w.start_s, w.end_s));
  };
  const FaultSpec d;
  for (const auto& [dir, r] : {std::pair{"down", &s.down}, std::pair{"up", &s.up}}) {
    num(fmt::format("can.{}.drop", dir).c_str(), r->drop, 0.0);
    num(fmt::format("can.{}.dup", dir).c_str(), r->dup, 0.0);
    num(fmt::format("can.{}.delay", dir).c_str(), r->delay, 0.0);
    num(fmt::format("can.{}.flip", dir).c_str(), r->flip, 0.0);
    num(fmt::format("can.{}.crc", dir).c_str(), r->crc, 0.0);
    num(fmt::format("can.{}.counter", dir).c_str(), r->counter, 0.0);
  }
  inum("can.delay_ticks", s.can_delay_ticks, d.can_delay_ticks);
  inum("can.channel", s.can_channel, 0);
  win("can.babble", s.babble);
  if (s.babble_id != d.babble_id) items.push_back(fmt::format("can.babble_id={:#x}", s.babble_id));
  inum("can.babble_per_tick", s.babble_per_tick, d.babble_per_tick);
  inum("can.babble_channel", s.babble_channel, 0);
  win("can.silence", s.silence);
  inum("can.silence_channel", s.silence_channel, 0);
  if (s.v2v_loss) items.push_back(fmt::format("v2v.loss={}", *s.v2v_loss));
  if (s.v2v_latency_ms) items.push_back(fmt::format("v2v.latency_ms={}", *s.v2v_latency_ms));
  if (s.v2v_jitter_ms) items.push_back(fmt::format("v2v.jitter_ms={}", *s.v2v_jitter_ms));
  if (s.v2v_outage) win("v2v.outage", *s.v2v_outage);
  if (s.ge_p_gb != d.ge_p_gb || s.ge_p_bg != d.ge_p_bg || s.ge_loss_bad != d.ge_loss_bad)
    items.push_back(fmt::format("v2v.ge={}:{}:{}", s.ge_p_gb, s.ge_p_bg, s.ge_loss_bad));
  num("v2v.reorder", s.v2v_reorder, 0.0);
  num("v2v.stale", s.v2v_stale, 0.0);
  inum("v2v.stale_age", s.v2v_stale_age, d.v2v_stale_age);
  num("spat.loss", s.spat_loss, 0.0);
  win("spat.outage", s.spat_outage);
  if (s.spat_change.active()) {
    items.push_back(fmt::format("spat.change_t={}", s.spat_change.t_s));
    inum("spat.change_light", s.spat_change.light, 0);
    num("spat.change_shift_s", s.spat_change.shift_s, 0.0);
    num("spat.change_green_s", s.spat_change.green_s, 0.0);
    num("spat.change_red_s", s.spat_change.red_s, 0.0);
  }
  num("radar.dropout", s.radar_dropout, 0.0);
  win("radar.outage", s.radar_outage);
  num("radar.noise_m", s.radar_noise_m, 0.0);
  inum("radar.channel", s.radar_channel, 0);
  if (s.restart_node > 0) items.push_back(fmt::format("ecu.restart={}@{}", s.restart_node, s.restart_t_s));
  if (s.stall_node > 0) {
    items.push_back(fmt::format("ecu.stall={}@{}", s.stall_node, s.stall_t_s));
    num("ecu.stall_ms", s.stall_ms, d.stall_ms);
  }
  inum("plan.drop_ff", s.plan_drop_ff, 0);
  inum("plan.drop_fc", s.plan_drop_fc, 0);
  std::string r;
  for (const auto& i : items) r += fmt::format("{}{}", r.empty() ? "" : ",", i);
  return r;
}

}  // namespace gw::sim

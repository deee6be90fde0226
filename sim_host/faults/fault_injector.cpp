#include "sim_host/faults/fault_injector.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "can_dbc/greenwave_dbc.hpp"
#include "firmware/e2e/e2e_profile.hpp"
#include "firmware/isotp/isotp_pci.hpp"

namespace gw::sim {

namespace {

// Stream numbers of the per-channel generators (seed mixed with SplitMix64's own increment).
enum Stream : std::uint64_t { kDown = 1, kUp, kGe, kBeacon, kRadar };

std::uint64_t stream_seed(std::uint64_t seed, std::size_t channel, Stream s) {
  SplitMix64 mix(seed ^ (0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(channel) * 8U + s)));
  return mix.next();
}

bool is_lockstep(const hal::CanFrame& f) { return f.id == dbc::SimSync::kId || f.id == dbc::EcuTickDone::kId; }
bool is_spat(const hal::CanFrame& f) { return f.id >= dbc::SpatLight0::kId && f.id <= dbc::SpatLight7::kId; }

bool on_channel(int selected, std::size_t k) { return selected == 0 || selected == static_cast<int>(k) + 1; }

}  // namespace

std::uint64_t FaultCounts::e2e_must_reject(int dir) const {
  return corrupted(dir) + duplicated[dir] + (dir == 0 ? v2v_reordered + v2v_stale : 0);
}

nlohmann::json to_json(const FaultCounts& c) {
  auto dir = [&](int d) {
    return nlohmann::json{{"dropped", c.dropped[d]},     {"duplicated", c.duplicated[d]}, {"delayed", c.delayed[d]},
                          {"bit_flips", c.bit_flips[d]}, {"bad_crc", c.bad_crc[d]},       {"bad_counter", c.bad_counter[d]},
                          {"corrupted", c.corrupted(d)}, {"e2e_must_reject", c.e2e_must_reject(d)}};
  };
  return {{"host_to_ecu", dir(0)},
          {"ecu_to_host", dir(1)},
          {"silenced", c.silenced},
          {"babble_frames", c.babble_frames},
          {"v2v_burst_lost", c.v2v_burst_lost},
          {"v2v_reordered", c.v2v_reordered},
          {"v2v_stale", c.v2v_stale},
          {"spat_lost", c.spat_lost},
          {"radar_dropouts", c.radar_dropouts},
          {"radar_noisy", c.radar_noisy},
          {"restarts", c.restarts},
          {"stalls", c.stalls},
          {"plan_ff_dropped", c.plan_ff_dropped},
          {"plan_fc_dropped", c.plan_fc_dropped}};
}

FaultInjector::FaultInjector(const FaultSpec& spec, int vehicles, std::uint64_t seed, int beacon_every_ticks)
    : spec_(spec), beacon_every_ticks_(std::max(1, beacon_every_ticks)), ch_(static_cast<std::size_t>(std::max(vehicles, 0))) {
  for (std::size_t k = 0; k < ch_.size(); ++k) {
    ch_[k].down_rng = SplitMix64(stream_seed(seed, k, kDown));
    ch_[k].up_rng = SplitMix64(stream_seed(seed, k, kUp));
    ch_[k].ge_rng = SplitMix64(stream_seed(seed, k, kGe));
    ch_[k].beacon_rng = SplitMix64(stream_seed(seed, k, kBeacon));
    ch_[k].radar_rng = SplitMix64(stream_seed(seed, k, kRadar));
    // The longest a frame is held: the CAN delay, or a reordered beacon's beacon period + 1.
    const auto hold_ticks = static_cast<std::size_t>(std::max(spec_.can_delay_ticks, beacon_every_ticks_ + 1)) + 1U;
    ch_[k].down_held.reserve(kHeldFramesPerTick * hold_ticks);
    ch_[k].up_held.reserve(kHeldFramesPerTick * hold_ticks);
    ch_[k].beacons.reserve(kBeaconHistory + 1U);
  }
}

bool FaultInjector::silenced(std::size_t k, double t_s) const {
  return spec_.silence.contains(t_s) && on_channel(spec_.silence_channel, k);
}

// Held frames due by `tick`: a prefix of the queue (it is ordered by due tick).
std::size_t FaultInjector::due_count(const std::vector<Held>& q, long tick) {
  std::size_t n = 0;
  while (n < q.size() && q[n].due_tick <= tick) ++n;
  return n;
}

void FaultInjector::push_held(std::vector<Held>& q, Held h) {
  // Ordered by due tick, first in first out among equals.
  auto it = std::upper_bound(q.begin(), q.end(), h, [](const Held& a, const Held& b) { return a.due_tick < b.due_tick; });
  q.insert(it, h);
}

void FaultInjector::can_faults(int dir, std::size_t k, const hal::CanFrame& f, long tick, SplitMix64& rng,
                               std::vector<Held>& held, std::vector<hal::CanFrame>& out) {
  double u[7];
  for (double& x : u) x = rng.uniform();  // always seven draws: rates do not shift the stream
  const CanFaultRates& r = dir == 0 ? spec_.down : spec_.up;
  if (!on_channel(spec_.can_channel, k) || !r.any()) {
    out.push_back(f);
    return;
  }
  const int idx = dbc::find_message_index(f.id);
  const bool protected_frame = idx >= 0 && dbc::kMessages[idx].has_e2e && f.len >= gw::fw::kE2eMinLength && !f.extended;
  if (u[0] < r.drop) {
    ++counts_.dropped[dir];
    return;
  }
  if (u[1] < r.dup) {
    ++counts_.duplicated[dir];
    out.push_back(f);
    out.push_back(f);
    return;
  }
  if (u[2] < r.delay) {
    ++counts_.delayed[dir];
    push_held(held, {tick + spec_.can_delay_ticks, f});
    return;
  }
  hal::CanFrame g = f;
  if (protected_frame && u[3] < r.flip) {
    const int bits = f.len * 8;
    const int bit = std::min(bits - 1, static_cast<int>(u[6] * bits));
    g.data[bit / 8] = static_cast<std::uint8_t>(g.data[bit / 8] ^ (1U << (bit % 8)));
    ++counts_.bit_flips[dir];
  } else if (protected_frame && u[4] < r.crc) {
    // XOR with a non-zero byte: the CRC is wrong whatever it was.
    g.data[gw::fw::kE2eCrcByte] =
        static_cast<std::uint8_t>(g.data[gw::fw::kE2eCrcByte] ^ (1 + static_cast<int>(u[6] * 254.999)));
    ++counts_.bad_crc[dir];
  } else if (protected_frame && u[5] < r.counter) {
    // Counter 15 is outside profile 1's 0..14: a valid CRC over an invalid sequence number.
    g.data[gw::fw::kE2eCounterByte] = static_cast<std::uint8_t>((g.data[gw::fw::kE2eCounterByte] & 0xF0U) | 0x0FU);
    g.data[gw::fw::kE2eCrcByte] = gw::fw::e2e_compute_crc(dbc::kMessages[idx].e2e_data_id, g.data, g.len);
    ++counts_.bad_counter[dir];
  }
  out.push_back(g);
}

void FaultInjector::down(std::size_t k, const hal::CanFrame& f, long tick, double t_s, std::vector<hal::CanFrame>& out) {
  if (!released_ || is_lockstep(f) || k >= ch_.size()) {
    out.push_back(f);
    return;
  }
  auto& c = ch_[k];
  if (silenced(k, t_s)) {
    ++counts_.silenced;
    return;
  }
  if (is_spat(f)) {
    const double u = c.down_rng.uniform();
    if (spec_.spat_outage.contains(t_s) || u < spec_.spat_loss) {
      ++counts_.spat_lost;
      return;
    }
  }
  hal::CanFrame g = f;
  if (f.id == dbc::V2vBeaconRx::kId) {
    const double u_stale = c.beacon_rng.uniform(), u_reorder = c.beacon_rng.uniform();
    c.beacons.push_back(f);
    if (c.beacons.size() > kBeaconHistory) c.beacons.erase(c.beacons.begin());
    const auto age = static_cast<std::size_t>(spec_.v2v_stale_age);
    if (u_stale < spec_.v2v_stale && c.beacons.size() > age) {
      g = c.beacons[c.beacons.size() - 1 - age];
      ++counts_.v2v_stale;
    } else if (u_reorder < spec_.v2v_reorder) {
      push_held(c.down_held, {tick + beacon_every_ticks_ + 1, f});
      ++counts_.v2v_reordered;
      return;
    }
  }
  can_faults(0, k, g, tick, c.down_rng, c.down_held, out);
}

void FaultInjector::down_due(std::size_t k, long tick, double t_s, std::vector<hal::CanFrame>& out) {
  if (!released_ || k >= ch_.size()) return;
  auto& q = ch_[k].down_held;
  const std::size_t due = due_count(q, tick);
  const bool quiet = silenced(k, t_s);
  for (std::size_t i = 0; i < due; ++i) {
    if (quiet) {
      ++counts_.silenced;
    } else {
      out.push_back(q[i].frame);
    }
  }
  q.erase(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(due));
  if (spec_.babble.contains(t_s) && on_channel(spec_.babble_channel, k) && !quiet) {
    hal::CanFrame b;
    b.id = spec_.babble_id;
    b.len = 8;
    std::fill(b.data, b.data + 8, std::uint8_t{0xAA});
    for (int i = 0; i < spec_.babble_per_tick; ++i) out.push_back(b);
    counts_.babble_frames += static_cast<std::uint64_t>(spec_.babble_per_tick);
  }
}

bool FaultInjector::plan_frame_lost(std::size_t k, const hal::CanFrame& f) {
  if (!on_channel(spec_.can_channel, k) || f.len == 0) return false;
  const auto pci = gw::fw::isotp::pci_type(f.data[0]);
  if (f.id == dbc::IsoTpPlanTx::kId && pci == gw::fw::isotp::PciType::first &&
      counts_.plan_ff_dropped < static_cast<std::uint64_t>(spec_.plan_drop_ff)) {
    ++counts_.plan_ff_dropped;
    return true;
  }
  if (f.id == dbc::IsoTpPlanRxFc::kId && pci == gw::fw::isotp::PciType::flow_control &&
      counts_.plan_fc_dropped < static_cast<std::uint64_t>(spec_.plan_drop_fc)) {
    ++counts_.plan_fc_dropped;
    return true;
  }
  return false;
}

void FaultInjector::up(std::size_t k, const hal::CanFrame& f, long tick, double t_s, std::vector<hal::CanFrame>& out) {
  if (k < ch_.size() && plan_frame_lost(k, f)) return;
  if (!released_ || is_lockstep(f) || k >= ch_.size()) {
    out.push_back(f);
    return;
  }
  if (silenced(k, t_s)) {
    ++counts_.silenced;
    return;
  }
  can_faults(1, k, f, tick, ch_[k].up_rng, ch_[k].up_held, out);
}

void FaultInjector::up_due(std::size_t k, long tick, std::vector<hal::CanFrame>& out) {
  if (!released_ || k >= ch_.size()) return;
  auto& q = ch_[k].up_held;
  const std::size_t due = due_count(q, tick);
  for (std::size_t i = 0; i < due; ++i) out.push_back(q[i].frame);
  q.erase(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(due));
}

bool FaultInjector::v2v_lost(std::size_t k, double t_s) {
  (void)t_s;
  if (!released_ || k >= ch_.size()) return false;
  auto& c = ch_[k];
  // Gilbert–Elliott: the state moves first, then the beacon is judged in the new state.
  const double u_move = c.ge_rng.uniform(), u_loss = c.ge_rng.uniform();
  c.ge_bad = c.ge_bad ? !(u_move < spec_.ge_p_bg) : u_move < spec_.ge_p_gb;
  if (c.ge_bad && u_loss < spec_.ge_loss_bad) {
    ++counts_.v2v_burst_lost;
    return true;
  }
  return false;
}

void FaultInjector::radar(std::size_t k, double t_s, bool& valid, double& gap_m) {
  if (!released_ || k >= ch_.size()) return;
  auto& c = ch_[k];
  const double u_drop = c.radar_rng.uniform(), u1 = c.radar_rng.uniform(), u2 = c.radar_rng.uniform();
  if (!valid || !on_channel(spec_.radar_channel, k)) return;
  if (spec_.radar_outage.contains(t_s) || u_drop < spec_.radar_dropout) {
    valid = false;
    gap_m = 0.0;
    ++counts_.radar_dropouts;
    return;
  }
  if (spec_.radar_noise_m > 0.0) {
    // Box–Muller (Box & Muller 1958): a standard normal from two uniforms.
    const double z = std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * std::numbers::pi * u2);
    gap_m = std::max(0.0, gap_m + spec_.radar_noise_m * z);
    ++counts_.radar_noisy;
  }
}

int FaultInjector::stall_due(double t_s) {
  if (!released_ || stall_done_ || spec_.stall_node <= 0 || t_s < spec_.stall_t_s) return 0;
  stall_done_ = true;
  ++counts_.stalls;
  return spec_.stall_node;
}

int FaultInjector::restart_due(double t_s) {
  if (!released_ || restart_done_ || spec_.restart_node <= 0 || t_s < spec_.restart_t_s) return 0;
  restart_done_ = true;
  ++counts_.restarts;
  return spec_.restart_node;
}

}  // namespace gw::sim

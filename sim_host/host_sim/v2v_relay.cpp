#include "sim_host/host_sim/v2v_relay.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/can_codec/frame_encoder.hpp"

namespace gw::sim {

std::uint64_t SplitMix64::next() {
  // SplitMix64 (Steele et al. 2014), the constants of its reference implementation.
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double SplitMix64::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

V2vRelay::V2vRelay(int vehicles, const V2vLinkConfig& cfg, double tick_s)
    : cfg_(cfg), tick_s_(tick_s), rng_(cfg.seed), to_(static_cast<std::size_t>(std::max(vehicles, 0))) {}

void V2vRelay::on_transmit(int from0, const hal::CanFrame& beacon, long seq, double t_s) {
  const int to0 = from0 + 1;
  if (to0 >= static_cast<int>(to_.size())) return;
  ++sent_;
  // Both draws are taken for every beacon so that changing the loss does not shift the
  // jitter sequence (and the reverse).
  const double u_loss = rng_.uniform();
  const double u_jitter = rng_.uniform();
  const bool forced = t_s >= cfg_.loss_window_start_s && t_s < cfg_.loss_window_end_s;
  if (forced || u_loss < cfg_.loss) {
    ++lost_;
    return;
  }
  // The ECU's beacon of tick n reaches the host after tick n's sync, so the earliest
  // delivery is before tick n+1's sync; latency and jitter add whole ticks (rounded).
  const double delay_s = cfg_.latency_s + cfg_.jitter_s * u_jitter;
  const long due_tick = seq + 1 + std::lround(delay_s / tick_s_);
  auto& q = to_[static_cast<std::size_t>(to0)];
  Pending p{due_tick, order_++, gw::fw::relay_v2v_beacon(beacon)};
  // Keep the queue ordered by due tick; jitter may reorder beacons, as a radio can.
  auto it = std::upper_bound(q.begin(), q.end(), p, [](const Pending& a, const Pending& b) {
    return a.due_tick != b.due_tick ? a.due_tick < b.due_tick : a.order < b.order;
  });
  q.insert(it, p);
}

std::vector<hal::CanFrame> V2vRelay::due(int to0, long seq) {
  std::vector<hal::CanFrame> out;
  if (to0 < 0 || to0 >= static_cast<int>(to_.size())) return out;
  auto& q = to_[static_cast<std::size_t>(to0)];
  while (!q.empty() && q.front().due_tick <= seq) {
    out.push_back(q.front().frame);
    q.pop_front();
    ++delivered_;
  }
  return out;
}

}  // namespace gw::sim

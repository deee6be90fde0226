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
    : cfg_(cfg), tick_s_(tick_s), rng_(cfg.seed), to_(static_cast<std::size_t>(std::max(vehicles, 0))) {
  // Beacons in flight to one vehicle: those sent within the longest delay (latency + jitter,
  // in ticks, plus the one-tick minimum), with room for a node sending several per tick.
  const double max_delay = std::isfinite(cfg.latency_s + cfg.jitter_s) ? cfg.latency_s + cfg.jitter_s : 0.0;
  const auto window = static_cast<std::size_t>(std::min(1e5, std::ceil(max_delay / tick_s) + 2.0));
  const std::size_t capacity = 4 * window + 16;
  for (auto& t : to_) t.q.reserve(capacity);
  out_.reserve(capacity);
}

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
  auto& t = to_[static_cast<std::size_t>(to0)];
  if (t.head > 0 && t.q.size() == t.q.capacity()) {  // reuse the delivered front before growing
    t.q.erase(t.q.begin(), t.q.begin() + static_cast<std::ptrdiff_t>(t.head));
    t.head = 0;
  }
  Pending p{due_tick, order_++, gw::fw::relay_v2v_beacon(beacon)};
  // Keep the queue ordered by due tick; jitter may reorder beacons, as a radio can.
  auto it = std::upper_bound(t.q.begin() + static_cast<std::ptrdiff_t>(t.head), t.q.end(), p,
                             [](const Pending& a, const Pending& b) {
                               return a.due_tick != b.due_tick ? a.due_tick < b.due_tick : a.order < b.order;
                             });
  t.q.insert(it, p);
}

std::span<const hal::CanFrame> V2vRelay::due(int to0, long seq) {
  out_.clear();
  if (to0 < 0 || to0 >= static_cast<int>(to_.size())) return {};
  auto& t = to_[static_cast<std::size_t>(to0)];
  while (t.head < t.q.size() && t.q[t.head].due_tick <= seq) {
    out_.push_back(t.q[t.head].frame);
    ++t.head;
    ++delivered_;
  }
  if (t.head == t.q.size()) {
    t.q.clear();
    t.head = 0;
  }
  return out_;
}

}  // namespace gw::sim

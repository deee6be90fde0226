// The V2V radio between neighbouring vehicles, as the host plays it: a beacon transmitted by
// vehicle k on its channel is delivered to vehicle k+1 after a latency with uniform jitter,
// or lost. Loss and jitter draw from a seeded SplitMix64 stream (Steele, Lea, Flood,
// "Fast splittable pseudorandom number generators", OOPSLA 2014), not from <random>'s
// distributions, whose output is implementation-defined: the same seed gives the same
// deliveries on every build. A forced-loss window (fault tests) drops every beacon sent in it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "hal/can_frame.hpp"

namespace gw::sim {

struct V2vLinkConfig {
  double latency_s = 0.0;  // added to the one-tick minimum of the lockstep exchange
  double jitter_s = 0.0;   // uniform in [0, jitter]
  double loss = 0.0;       // probability a beacon is lost, [0, 1]
  std::uint64_t seed = 1;
  // Every beacon sent at t in [loss_window_start_s, loss_window_end_s) is lost (end < start: none).
  double loss_window_start_s = 0.0;
  double loss_window_end_s = -1.0;
};

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  // Uniform in [0, 1) from the top 53 bits.
  double uniform();

 private:
  std::uint64_t state_;
};

class V2vRelay {
 public:
  // links: one per sending vehicle (0-based); beacons from the last vehicle go nowhere.
  V2vRelay(int vehicles, const V2vLinkConfig& cfg, double tick_s);

  // Vehicle `from0` transmitted `beacon` (its V2vBeaconTx frame) during the host's tick number
  // `seq` (counting every SimSync, hold ticks included), at simulated time t_s.
  void on_transmit(int from0, const hal::CanFrame& beacon, long seq, double t_s);
  // Beacons due for delivery to vehicle `to0` before tick `seq`'s SimSync, in due order,
  // already re-identified as V2vBeaconRx (bytes unchanged, relay_v2v_beacon). The view is
  // valid until the next call; nothing is allocated while the beacons in flight stay within
  // the capacity reserved for the configured latency and jitter.
  std::span<const hal::CanFrame> due(int to0, long seq);

  std::uint64_t sent() const { return sent_; }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t delivered() const { return delivered_; }

 private:
  struct Pending {
    long due_tick;
    std::uint64_t order;
    hal::CanFrame frame;
  };
  V2vLinkConfig cfg_;
  double tick_s_;
  SplitMix64 rng_;
  // Per receiving vehicle: the beacons in flight, [head, end) sorted by (due_tick, order).
  struct Queue {
    std::vector<Pending> q;
    std::size_t head = 0;
  };
  std::vector<Queue> to_;
  std::vector<hal::CanFrame> out_;  // due()'s result
  std::uint64_t order_ = 0;
  std::uint64_t sent_ = 0, lost_ = 0, delivered_ = 0;
};

}  // namespace gw::sim

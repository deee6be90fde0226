// FaultInjector: the FrameFaults seam driven by a FaultSpec and the run's seed. Every random
// draw comes from SplitMix64 streams (v2v_relay.hpp), one per (kind, channel), each seeded
// from the run seed and its stream number, and a fixed number of draws is taken per frame, so
// changing one fault's rate does not shift another's sequence and the same seed replays the
// same faults frame for frame. Counts what it injected (FaultCounts) for the run's report.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim_host/faults/fault_spec.hpp"
#include "sim_host/host_sim/frame_faults.hpp"
#include "sim_host/host_sim/v2v_relay.hpp"

namespace gw::sim {

struct FaultCounts {
  // [0] host → ECU, [1] ECU → host
  std::uint64_t dropped[2] = {}, duplicated[2] = {}, delayed[2] = {};
  std::uint64_t bit_flips[2] = {}, bad_crc[2] = {}, bad_counter[2] = {};  // E2E-protected frames only
  std::uint64_t silenced = 0;      // frames not carried in a silence window (both directions)
  std::uint64_t babble_frames = 0;
  std::uint64_t v2v_burst_lost = 0, v2v_reordered = 0, v2v_stale = 0;
  std::uint64_t spat_lost = 0;
  std::uint64_t radar_dropouts = 0, radar_noisy = 0;
  std::uint64_t restarts = 0;
  std::uint64_t stalls = 0;
  std::uint64_t plan_ff_dropped = 0, plan_fc_dropped = 0;  // FaultSpec::plan_drop_ff / _fc
  std::uint64_t corrupted(int dir) const { return bit_flips[dir] + bad_crc[dir] + bad_counter[dir]; }
  // Frames a receiver's E2E check must reject: every corrupted one and every duplicate
  // (REPEATED), reordered and stale beacon (out of sequence).
  std::uint64_t e2e_must_reject(int dir) const;
};

nlohmann::json to_json(const FaultCounts& c);

class FaultInjector final : public FrameFaults {
 public:
  // vehicles: channels; beacon_every_ticks: the V2V beacon period in ticks (reordering holds a
  // beacon one period plus one tick).
  FaultInjector(const FaultSpec& spec, int vehicles, std::uint64_t seed, int beacon_every_ticks);

  void on_release() override { released_ = true; }
  void down(std::size_t k, const hal::CanFrame& f, long tick, double t_s, std::vector<hal::CanFrame>& out) override;
  void down_due(std::size_t k, long tick, double t_s, std::vector<hal::CanFrame>& out) override;
  void up(std::size_t k, const hal::CanFrame& f, long tick, double t_s, std::vector<hal::CanFrame>& out) override;
  void up_due(std::size_t k, long tick, std::vector<hal::CanFrame>& out) override;
  bool v2v_lost(std::size_t k, double t_s) override;
  void radar(std::size_t k, double t_s, bool& valid, double& gap_m) override;
  int restart_due(double t_s) override;
  int stall_due(double t_s) override;
  double stall_ms() const override { return spec_.stall_ms; }

  const FaultCounts& counts() const { return counts_; }
  const FaultSpec& spec() const { return spec_; }

 private:
  struct Held {
    long due_tick;
    hal::CanFrame frame;
  };
  struct Channel {
    SplitMix64 down_rng{1}, up_rng{1}, ge_rng{1}, beacon_rng{1}, radar_rng{1};
    // Sized at construction (kHeldFramesPerTick per tick of the longest hold), so the run
    // phase does not allocate; ordered by due tick.
    std::vector<Held> down_held, up_held;
    bool ge_bad = false;
    std::vector<hal::CanFrame> beacons;  // the last kBeaconHistory delivered beacons, newest at the back
  };
  // The CAN frame faults of one direction; false = the frame was consumed (dropped / held).
  void can_faults(int dir, std::size_t k, const hal::CanFrame& f, long tick, SplitMix64& rng,
                  std::vector<Held>& held, std::vector<hal::CanFrame>& out);
  bool silenced(std::size_t k, double t_s) const;
  // The plan-transfer frame faults (FaultSpec::plan_drop_ff / _fc): true = f is lost.
  bool plan_frame_lost(std::size_t k, const hal::CanFrame& f);
  static void push_held(std::vector<Held>& q, Held h);
  static std::size_t due_count(const std::vector<Held>& q, long tick);
  // Frames one channel carries in one tick, each direction, with room to spare: VehicleState,
  // Radar, SPaT and its MAC per light, beacons and their MACs, ISO-TP relays, ECU frames.
  static constexpr std::size_t kHeldFramesPerTick = 64;
  static constexpr std::size_t kBeaconHistory = 16;  // the stale-beacon fault's longest age

  FaultSpec spec_;
  int beacon_every_ticks_;
  std::vector<Channel> ch_;
  FaultCounts counts_{};
  bool released_ = false;
  bool restart_done_ = false;
  bool stall_done_ = false;
};

}  // namespace gw::sim

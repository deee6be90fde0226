// The faults of one bus run as named parameters (docs/campaigns.md "Fault spec"): parsed from
// `greenwave run --faults 'key=value,…'`, printed back in canonical form for the replay
// command. Every random draw of a run comes from the run's seed (--seed), so the spec and
// the seed together reproduce it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "sim_host/world/light_change.hpp"

namespace gw::sim {

// A time window [start_s, end_s) of simulated time after release; empty when end <= start.
struct FaultWindow {
  double start_s = 0.0;
  double end_s = -1.0;
  bool active() const { return end_s > start_s; }
  bool contains(double t) const { return t >= start_s && t < end_s; }
};

// Per-frame fault probabilities in one direction of every vehicle channel. At most one fault
// hits a frame, tried in this order.
struct CanFaultRates {
  double drop = 0.0;     // the frame is not delivered
  double dup = 0.0;      // delivered twice (the copy right after the original)
  double delay = 0.0;    // held back `FaultSpec::can_delay_ticks` ticks
  double flip = 0.0;     // one payload bit inverted (E2E-protected frames only)
  double crc = 0.0;      // E2E CRC byte replaced by a wrong one (E2E-protected frames only)
  double counter = 0.0;  // E2E counter set to 15, outside 0..14, CRC recomputed (E2E only)
  bool any() const { return drop > 0 || dup > 0 || delay > 0 || flip > 0 || crc > 0 || counter > 0; }
};

struct FaultSpec {
  // CAN: host → ECU ("down") and ECU → host ("up"), on channel can_channel (0 = every channel).
  CanFaultRates down{}, up{};
  int can_delay_ticks = 3;
  int can_channel = 0;
  // Babbling node: during the window, babble_per_tick frames of ID babble_id (default 0x001,
  // above every DBC message in arbitration) on channel babble_channel (0 = every channel).
  FaultWindow babble{};
  std::uint32_t babble_id = 0x001;
  int babble_per_tick = 16;
  int babble_channel = 0;
  // Bus silence: no frame in either direction (lockstep frames excepted) during the window.
  FaultWindow silence{};
  int silence_channel = 0;
  // V2V radio (beside --v2v-loss/-latency/-jitter/-outage, which the spec may also set).
  std::optional<double> v2v_loss, v2v_latency_ms, v2v_jitter_ms;
  std::optional<FaultWindow> v2v_outage;
  // Gilbert–Elliott burst loss per link (Gilbert 1960, Elliott 1963): good → bad with
  // probability ge_p_gb per beacon, bad → good with ge_p_bg; a beacon sent in the bad state
  // is lost with probability ge_loss_bad (in the good state the i.i.d. v2v loss applies).
  double ge_p_gb = 0.0, ge_p_bg = 1.0, ge_loss_bad = 1.0;
  // Reordering: a beacon is held back by one beacon period plus one tick, so the next one
  // overtakes it. Stale beacon: a delivery is replaced by the beacon sent stale_age beacons
  // earlier (the beacon carries no timestamp: its E2E counter is what dates it).
  double v2v_reorder = 0.0;
  double v2v_stale = 0.0;
  int v2v_stale_age = 5;
  // SPaT: per-frame loss and an outage window (every SpatLightN frame of every channel).
  double spat_loss = 0.0;
  FaultWindow spat_outage{};
  // SPaT phase change: the light's program changes at spat_change.t_s (the World's lights
  // and the SPaT frames both; sim_host/world/light_change.hpp).
  LightChange spat_change{};
  // Radar of every follower (or radar_channel only): per-frame dropout (NoTarget), an outage
  // window, and Gaussian noise of standard deviation radar_noise_m on the gap.
  double radar_dropout = 0.0;
  FaultWindow radar_outage{};
  double radar_noise_m = 0.0;
  int radar_channel = 0;
  // ECU: power-cycle of node restart_node (1-based) at simulated time restart_t_s (0 = none):
  // in-process ECUs get a fresh image (RAM re-initialised); ECU processes are killed
  // (SIGKILL) and the same node is started again.
  int restart_node = 0;
  double restart_t_s = 0.0;
  // ECU stall: process of node stall_node (1-based) stopped (SIGSTOP) at simulated time
  // stall_t_s and continued (SIGCONT) stall_ms of real time later (0 = none; ECU processes
  // in real time only).
  int stall_node = 0;
  double stall_t_s = 0.0;
  double stall_ms = 500.0;
  // Plan transfer (the ISO-TP hops before release): the first plan_drop_ff First Frames the
  // ECUs send on IsoTpPlanTx (0x602) and the first plan_drop_fc flow controls on
  // IsoTpPlanRxFc (0x601), counted over the channels can_channel selects, are lost on the way
  // to the host, so the senders' N_Bs runs out and their restart rule acts
  // (firmware/ecu_node/plan_transfer.hpp). Counts, not probabilities: no random draw.
  int plan_drop_ff = 0;
  int plan_drop_fc = 0;

  bool any_can() const { return down.any() || up.any() || babble.active() || silence.active(); }
};

// Parses "key=value,key=value"; on error returns nothing and sets `error` to a message naming
// the key and what was wrong. Empty text = no faults.
std::optional<FaultSpec> parse_fault_spec(const std::string& text, std::string& error);
// Canonical text (only non-default keys, fixed order): parse_fault_spec(to_text(s)) == s.
std::string to_text(const FaultSpec& s);
// The keys parse_fault_spec accepts, for --help and errors.
const char* fault_spec_keys();

}  // namespace gw::sim

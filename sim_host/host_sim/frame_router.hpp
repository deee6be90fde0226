// What the host passes on from one vehicle's channel to its neighbours' (docs/bus_protocol.md):
// plans travel predecessor → successor over ISO-TP, so vehicle k's IsoTpPlanTx (0x602) goes
// to vehicle k+1 as IsoTpPlanRx (0x600), and k+1's flow control IsoTpPlanRxFc (0x601) back
// to k as IsoTpPlanTxFc (0x603); the last vehicle's First Frame is answered by the host
// (plan_flow_control.hpp). The platoon-aware leader's PlatoonRound goes on to the successor,
// PlatoonReport back to the predecessor (docs/platoon_leader.md). Bytes unchanged, in the
// order they came; each channel's frames go out on the next tick, before its SimSync.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "hal/can_frame.hpp"

namespace gw::sim {

class FrameRouter {
 public:
  // vehicles channels (0-based k = vehicle k+1); reserve: frames per channel and tick the
  // queues hold without allocating.
  FrameRouter(std::size_t vehicles, std::size_t reserve);

  // A frame the host accepted from channel k; iso_tp: the decoder took it as a raw ISO-TP
  // frame (FrameDecoder's DecodeResult::iso_tp). Frames that go nowhere are ignored.
  void route(std::size_t k, const hal::CanFrame& f, bool iso_tp);

  // The frames due on channel k next tick, in order; clear(k) once they are sent.
  const std::vector<hal::CanFrame>& due(std::size_t k) const { return out_[k]; }
  void clear(std::size_t k) { out_[k].clear(); }

  // ISO-TP frames passed on between neighbours (the host's own flow control not counted).
  std::uint64_t isotp_relayed() const { return isotp_relayed_; }

 private:
  std::vector<std::vector<hal::CanFrame>> out_;
  std::uint64_t isotp_relayed_ = 0;
};

}  // namespace gw::sim

// A CanPort on a broadcast ring (ring_layout.hpp). Delivery: every frame published on the
// channel after this port was created, in publication order (one total order for all
// senders, as on a real bus), except the port's own frames unless receive-own is on.
// One port = one node; use it from one thread at a time for receive (send may be another).
#pragma once

#include <memory>

#include "hal/can_port.hpp"
#include "hal/ringbus/ring_layout.hpp"

namespace gw::hal::ring {

class RingPort final : public CanPort {
 public:
  explicit RingPort(std::shared_ptr<RingMemory> memory);

  Status send(const CanFrame& frame) override;
  Status receive(CanFrame& frame, std::uint64_t timeout_us) override;
  CanErrorState error_state() const override;

  std::uint32_t node_uid() const { return uid_; }

 private:
  // Reads the next frame at the cursor if one is published; false when none is.
  bool next_published(CanFrame& frame, std::uint32_t& sender);
  void wait_for_publish(std::uint64_t timeout_ns);

  std::shared_ptr<RingMemory> memory_;
  RingHeader* header_;
  RingSlot* slots_;
  std::uint32_t uid_;
  std::uint64_t cursor_;
  CanErrorState errors_;
};

}  // namespace gw::hal::ring

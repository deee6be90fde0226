// A CanPort on a broadcast ring (ring_layout.hpp). Delivery: every frame published on the
// channel after this port was created, in publication order (one total order for all
// senders, as on a real bus), except the port's own frames unless receive-own is on.
// One port = one node; use it from one thread at a time for receive (send may be another).
// A port opened on a wake group (wake_group.hpp) sleeps on the group's word too, and can
// defer the wakes it owes the group's readers to one flush.
#pragma once

#include <memory>

#include "hal/can_port.hpp"
#include "hal/ringbus/ring_layout.hpp"
#include "hal/ringbus/wake_group.hpp"

namespace gw::hal::ring {

class RingPort final : public CanPort {
 public:
  // group: null = none. It must be process-shared exactly when the ring is.
  explicit RingPort(std::shared_ptr<RingMemory> memory, std::shared_ptr<WakeGroup> group = nullptr);
  ~RingPort() override;
  RingPort(const RingPort&) = delete;
  RingPort& operator=(const RingPort&) = delete;

  Status send(const CanFrame& frame) override;
  Status receive(CanFrame& frame, std::uint64_t timeout_us) override;
  CanErrorState error_state() const override;
  // While on, a frame that must wake a sleeping reader of this port's wake group only marks
  // the group pending; flush_wakes() rings it. Turning it off flushes. Without a group, or
  // for readers not on it, wakes stay immediate.
  void defer_wakes(bool on) override;
  void flush_wakes() override;

  std::uint32_t node_uid() const { return uid_; }
  // The WakeSlot this port's wake-up filter holds, -1 without one (or none was free).
  int wake_slot() const { return wake_slot_; }
  // The port's wake group, null without one.
  const WakeGroup* wake_group() const { return group_.get(); }
  // True when the wake-up filter's sleeps also wait on the wake group's word.
  bool sleeps_on_group() const { return wake_slot_ >= 0 && header_->wake[wake_slot_].group.load() != 0; }
  // True while receive() sleeps on the wake-up filter (for tests that must know it blocks).
  bool asleep_on_wake_filter() const {
    return wake_slot_ >= 0 && header_->wake[wake_slot_].sleeping.load(std::memory_order_seq_cst) != 0;
  }
  // Sleeps that ended by their timeout rather than by a wake-up.
  std::uint64_t wait_timeouts() const { return wait_timeouts_.load(std::memory_order_relaxed); }
  // Sleeps (futex waits) entered in receive().
  std::uint64_t sleeps() const { return sleeps_.load(std::memory_order_relaxed); }

 protected:
  void apply_wakeup_filter() override;

 private:
  // Reads the next frame at the cursor if one is published; false when none is.
  bool next_published(CanFrame& frame, std::uint32_t& sender);
  void wait_for_publish(std::uint64_t timeout_ns, std::uint64_t deadline_ns);
  // Filtered sleep on the slot's futex word and, if grouped, the group's; false on timeout.
  bool sleep_on_wake_slot(WakeSlot& w, std::uint32_t seen_slot, std::uint32_t seen_group, std::uint64_t timeout_ns,
                          std::uint64_t deadline_ns);
  // Filtered sleep: true if an unread frame from another node passes the wake-up filter
  // (or could not be read consistently: then do not sleep).
  bool wake_frame_unread() const;
  void release_wake_slot();
  // Writer side: wakes the filtered sleepers whose filter this frame passes.
  void wake_filtered(const CanFrame& frame);

  std::shared_ptr<RingMemory> memory_;
  std::shared_ptr<WakeGroup> group_;
  RingHeader* header_;
  RingSlot* slots_;
  std::uint32_t uid_;
  std::uint64_t cursor_;
  int wake_slot_ = -1;
  bool deferring_ = false;
  // Atomic only so that a test thread may read them while receive() runs.
  std::atomic<std::uint64_t> wait_timeouts_{0};
  std::atomic<std::uint64_t> sleeps_{0};
  CanErrorState errors_;
};

}  // namespace gw::hal::ring

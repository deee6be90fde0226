// The CAN port interface: the only way firmware talks to a bus (docs/spec.md §3.2). Backends
// (SocketCAN, the user-space bus, the in-process bus) implement it on the host side; the
// firmware sees only this header, which pulls in no OS header.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/can_frame.hpp"
#include "hal/can_status.hpp"

namespace gw::hal {

// Flag bits of the "raw" identifier space used by filters, the same values as linux/can.h
// (CAN_EFF_FLAG, CAN_RTR_FLAG) so a filter written for SocketCAN means the same here.
inline constexpr std::uint32_t kCanEffFlag = 0x80000000U;
inline constexpr std::uint32_t kCanRtrFlag = 0x40000000U;
inline constexpr std::uint32_t kCanSffMask = 0x000007FFU;
inline constexpr std::uint32_t kCanEffMask = 0x1FFFFFFFU;

// Identifier plus EFF/RTR flag bits, as struct can_frame's can_id carries them.
constexpr std::uint32_t raw_can_id(const CanFrame& f) {
  return f.id | (f.extended ? kCanEffFlag : 0U) | (f.rtr ? kCanRtrFlag : 0U);
}

// SocketCAN's struct can_filter semantics (Documentation/networking/can.rst §4.1.1): a frame
// passes when (raw_can_id(frame) & mask) == (id & mask). Include kCanEffFlag in both to tell
// standard from extended IDs.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  constexpr bool matches(const CanFrame& f) const { return (raw_can_id(f) & mask) == (id & mask); }
};

enum class ErrorLevel : std::uint8_t { error_active, error_warning, error_passive, bus_off };

struct CanErrorState {
  ErrorLevel level = ErrorLevel::error_active;
  std::uint8_t tx_error_counter = 0;  // TEC / REC as the controller reports them (ISO 11898-1 §12)
  std::uint8_t rx_error_counter = 0;
  std::uint32_t tx_errors = 0;        // sends that failed (buffer full, I/O error)
  std::uint32_t rx_overruns = 0;      // frames lost because this node did not read fast enough
  std::uint32_t dropped = 0;          // frames rejected as invalid (bad len/id) on send or receive
};

class CanPort {
 public:
  static constexpr std::size_t kMaxFilters = 16;

  virtual ~CanPort() = default;

  // Queues one frame for transmission. kInvalidFrame when validate_frame() rejects it.
  virtual Status send(const CanFrame& frame) = 0;
  // Waits up to timeout_us (0 = poll, no wait) for a frame that passes the filters.
  virtual Status receive(CanFrame& frame, std::uint64_t timeout_us) = 0;
  virtual CanErrorState error_state() const = 0;

  // Replaces the acceptance filters (at most kMaxFilters; more gives kInvalidArgument). As
  // with CAN_RAW_FILTER, a frame is accepted if ANY filter matches, and an empty set
  // accepts NOTHING. The default is one accept-all filter; clear_filters() restores it.
  Status set_filters(const CanFilter* filters, std::size_t count) {
    if (count > kMaxFilters) return Status::invalid_argument;
    for (std::size_t i = 0; i < count; ++i) filters_[i] = filters[i];
    filter_count_ = count;
    return apply_filters();
  }
  Status clear_filters() {
    filters_[0] = CanFilter{};
    filter_count_ = 1;
    return apply_filters();
  }
  // Wake-up filter, like enabling a CAN controller's receive interrupt for some message
  // buffers only: when receive() finds nothing queued and has to block, it is woken only by
  // an accepted frame that also passes this filter (or by its timeout). Frames arriving
  // meanwhile stay queued and are returned first, in order; nothing is lost or reordered.
  // A hint for backends that can honour it (the ring buses); others (SocketCAN) wake on
  // every frame, which callers allow for anyway. Default: every accepted frame wakes.
  void set_wakeup_filter(const CanFilter& f) {
    wake_filter_ = f;
    has_wake_filter_ = true;
    apply_wakeup_filter();
  }
  void clear_wakeup_filter() {
    wake_filter_ = CanFilter{};
    has_wake_filter_ = false;
    apply_wakeup_filter();
  }
  bool has_wakeup_filter() const { return has_wake_filter_; }
  const CanFilter& wakeup_filter() const { return wake_filter_; }

  // Deferred wake-ups, for a writer that sends a burst to many sleeping readers at once (the
  // lockstep host: one SimSync per channel). While on, a backend that can (a ring port on a
  // wake group, hal/ringbus/wake_group.hpp) does not wake each reader as its wake frame is
  // published but rings all of them with one call in flush_wakes(); turning it off flushes.
  // Frames are published at send() either way: only the moment readers wake changes. Other
  // backends wake at once, and both calls do nothing.
  virtual void defer_wakes(bool on) { (void)on; }
  virtual void flush_wakes() {}

  // CAN_RAW_RECV_OWN_MSGS: default off, a node does not see its own frames.
  void set_receive_own(bool on) {
    receive_own_ = on;
    apply_receive_own();
  }
  bool receive_own() const { return receive_own_; }

  bool accepts(const CanFrame& f) const {
    for (std::size_t i = 0; i < filter_count_; ++i) {
      if (filters_[i].matches(f)) return true;
    }
    return false;
  }
  std::size_t filter_count() const { return filter_count_; }
  const CanFilter& filter(std::size_t i) const { return filters_[i]; }

 protected:
  // Backends that filter in the kernel (SocketCAN) push the set down here.
  virtual Status apply_filters() { return Status::ok; }
  virtual void apply_receive_own() {}
  virtual void apply_wakeup_filter() {}

 private:
  CanFilter filters_[kMaxFilters] = {};
  std::size_t filter_count_ = 1;  // filters_[0] = {0, 0}: accept all
  bool receive_own_ = false;
  CanFilter wake_filter_{};
  bool has_wake_filter_ = false;
};

}  // namespace gw::hal

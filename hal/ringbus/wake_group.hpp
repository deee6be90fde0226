// A wake group: one futex word that the readers of many channels sleep on, so that a writer
// that has just sent every channel its wake frame (the lockstep host: a SimSync per vehicle)
// wakes them all with one FUTEX_WAKE instead of one per channel. Host code.
//
// Readers: a RingPort opened with a group (?wake=<group>, hal/factory/bus_uri.hpp) whose
// wake-up filter holds a WakeSlot marks the slot with the group's token and sleeps on both
// the slot's own futex word and the group's (futex_waitv, Linux ≥ 5.16; without it the port
// ignores the group and sleeps on its slot alone, as an ungrouped port does). Any writer can
// therefore still wake it through the slot; a group ring wakes every sleeper of the group,
// and those whose wake frame has not come re-check their ring and sleep again.
//
// Writers: a port on the group with deferred wakes (CanPort::defer_wakes) that publishes a
// frame passing a sleeping grouped reader's filter only marks the group pending (process-
// local state, shared by every port of this process on the group); flush rings it once. All
// other wakes stay immediate, one per slot, as without a group.
//
// Memory: ubus groups are a file like a channel's (shm_segment.hpp, same stale-file rules),
// inproc groups live on the heap; either way one WakeGroup object per group and process.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace gw::hal::ring {

inline constexpr std::uint32_t kWakeGroupMagic = 0x47574731;  // "GWG1"
inline constexpr std::uint32_t kWakeGroupVersion = 1;

struct alignas(64) WakeGroupHeader {
  std::atomic<std::uint32_t> magic;  // stored last (release) when initialisation is complete
  std::uint32_t version;
  std::uint32_t token;  // nonzero, fixed at initialisation; grouped WakeSlots carry it
  alignas(64) std::atomic<std::uint32_t> word;      // bumped by every ring; grouped readers sleep on it
  std::atomic<std::uint32_t> sleepers;  // grouped readers between their announce and their wake-up
};

class WakeGroup {
 public:
  virtual ~WakeGroup() = default;
  WakeGroupHeader* header() const { return header_; }
  bool process_shared() const { return process_shared_; }
  std::uint32_t token() const { return header_->token; }

  // A deferred wake: the next flush() rings the group.
  void mark_pending() { pending_.store(true, std::memory_order_release); }
  // Rings the group once if a wake is pending (no system call otherwise). Covers the sends
  // that happen-before it, whichever of this process's ports on the group made them.
  void flush() {
    if (pending_.load(std::memory_order_relaxed) && pending_.exchange(false, std::memory_order_acq_rel)) ring();
  }
  // Bumps the word and wakes every grouped sleeper, with one FUTEX_WAKE, if any sleeps.
  void ring();

 protected:
  WakeGroupHeader* header_ = nullptr;
  bool process_shared_ = false;

 private:
  std::atomic<bool> pending_{false};
};

// Initialises a zeroed region (creator only; the caller serialises creation).
void wake_group_init(void* memory, std::uint32_t token, bool process_shared);
// Checks magic/version/size of an existing region; empty string when fine.
const char* wake_group_check(const WakeGroupHeader& h, std::size_t mapped_bytes);
// A fresh nonzero token for a group being initialised.
std::uint32_t new_wake_group_token();

}  // namespace gw::hal::ring

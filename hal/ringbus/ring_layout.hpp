// Memory layout of one bus channel as a broadcast ring: the common core of the user-space
// bus (ubus:, the ring lives in a file mapped from /dev/shm by every process) and of the
// in-process bus (inproc:, the ring lives on the heap). Host code.
//
// Why a ring and not sockets: a writer appends every frame once, whatever the number of
// nodes, under an uncontended process-shared mutex (no syscall), and wakes sleeping readers
// with one futex call only when someone sleeps. Each reader owns its cursor, so a slow or
// dead node never blocks the others: like a SocketCAN socket whose receive queue overflows,
// it loses the oldest frames and counts them as rx overruns. (Unix datagram sockets were
// rejected: net.unix.max_dgram_qlen is 10 here, so senders would block on each other and
// could deadlock; UDP multicast on lo needs a route and drops silently under load.)
#pragma once

#include <pthread.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace gw::hal::ring {

inline constexpr std::uint32_t kMagic = 0x47574231;  // "GWB1"
inline constexpr std::uint32_t kVersion = 4;  // 2: wake-up slots (WakeSlot); 3: WakeSlot::group; 4: write_lock
inline constexpr std::uint32_t kDefaultCapacity = 4096;  // frames; 4096 × 88 B ≈ 360 KiB
inline constexpr std::uint64_t kSlotWriting = ~std::uint64_t{0};
// Readers with a wake-up filter (CanPort::set_wakeup_filter) per channel; a port that finds
// none free wakes on every frame, as without a filter.
inline constexpr std::uint32_t kWakeSlots = 8;

static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "ring needs lock-free 64-bit atomics");

// One reader's wake-up filter. The reader sets `sleeping`, snapshots `futex_word`, re-checks
// the ring for a matching frame and sleeps on `futex_word`; a writer that publishes a
// matching frame while `sleeping` is set bumps `futex_word` and wakes it. Only that reader
// wakes: the frames before it stay unread until the one it waits for arrives. A reader on a
// wake group (wake_group.hpp) also sleeps on the group's word and says so in `group`, so that
// a writer deferring its wakes on the same group rings the group instead (once per flush).
struct alignas(64) WakeSlot {
  std::atomic<std::uint32_t> owner;  // node uid of the port using the slot, 0 = free
  std::atomic<std::uint32_t> sleeping;
  std::atomic<std::uint32_t> id;     // CanFilter on raw_can_id (EFF/RTR flag bits included)
  std::atomic<std::uint32_t> mask;
  std::atomic<std::uint32_t> futex_word;
  std::atomic<std::uint32_t> group;  // token of the WakeGroup the reader also sleeps on, 0 = none
};

struct alignas(64) RingHeader {
  std::atomic<std::uint32_t> magic;  // stored last (release) when initialisation is complete
  std::uint32_t version;
  std::uint32_t capacity;
  std::uint32_t slot_size;
  pthread_mutex_t write_mutex;  // ubus: PTHREAD_PROCESS_SHARED + PTHREAD_MUTEX_ROBUST
  // inproc: a spin lock instead of write_mutex (one atomic exchange to take it, a store to
  // give it back). No writer can die alone in one process, and the critical section is a
  // slot copy, shorter than a mutex's two atomic operations and calls.
  std::atomic<std::uint32_t> write_lock;
  std::atomic<std::uint64_t> write_seq;  // number of frames ever published
  std::atomic<std::uint32_t> next_node_uid;
  alignas(64) std::atomic<std::uint32_t> futex_seq;  // low 32 bits of write_seq; readers sleep on it
  std::atomic<std::uint32_t> sleepers;           // readers sleeping without a wake-up filter
  std::atomic<std::uint32_t> filtered_sleepers;  // readers sleeping on a WakeSlot
  WakeSlot wake[kWakeSlots];
};

// Frame stored as atomics so a reader racing a writer (seqlock, below) is well defined.
struct RingSlot {
  std::atomic<std::uint64_t> seq;     // frame sequence + 1 when valid, kSlotWriting while written
  std::atomic<std::uint64_t> header;  // id | len << 32 | flags << 40 | fd_flags << 48
  std::atomic<std::uint32_t> sender;  // node uid of the writer
  std::uint32_t reserved;
  std::atomic<std::uint64_t> data[8];
};
static_assert(sizeof(RingSlot) == 88);

constexpr std::size_t ring_bytes(std::uint32_t capacity) {
  return sizeof(RingHeader) + std::size_t{capacity} * sizeof(RingSlot);
}

// Owner of one channel's memory (heap or shared mapping); ports hold it by shared_ptr.
class RingMemory {
 public:
  virtual ~RingMemory() = default;
  RingHeader* header() const { return header_; }
  RingSlot* slots() const { return reinterpret_cast<RingSlot*>(header_ + 1); }
  bool process_shared() const { return process_shared_; }

 protected:
  RingHeader* header_ = nullptr;
  bool process_shared_ = false;
};

// Initialises a zeroed region (creator only; the caller serialises creation).
bool ring_init(void* memory, std::uint32_t capacity, bool process_shared);
// Checks magic/version/capacity of an existing region; empty string when fine.
const char* ring_check(const RingHeader& h, std::size_t mapped_bytes);

}  // namespace gw::hal::ring

#include "hal/ringbus/ring_layout.hpp"

#include <cstring>
#include <new>

namespace gw::hal::ring {

bool ring_init(void* memory, std::uint32_t capacity, bool process_shared) {
  std::memset(memory, 0, ring_bytes(capacity));
  auto* h = new (memory) RingHeader;
  h->version = kVersion;
  h->capacity = capacity;
  h->slot_size = sizeof(RingSlot);
  pthread_mutexattr_t attr;
  pthread_mutexattr_init(&attr);
  if (process_shared) {
    pthread_mutexattr_setpshared(&attr, PTHREAD_PROCESS_SHARED);
    // Robust: a node killed while publishing must not wedge the channel for everyone else.
    // (The in-process ring takes write_lock instead.)
    pthread_mutexattr_setrobust(&attr, PTHREAD_MUTEX_ROBUST);
  }
  const int rc = pthread_mutex_init(&h->write_mutex, &attr);
  pthread_mutexattr_destroy(&attr);
  if (rc != 0) return false;
  h->write_lock.store(0);
  h->write_seq.store(0);
  h->next_node_uid.store(1);
  h->futex_seq.store(0);
  h->sleepers.store(0);
  h->filtered_sleepers.store(0);
  auto* slots = reinterpret_cast<RingSlot*>(h + 1);
  for (std::uint32_t i = 0; i < capacity; ++i) new (&slots[i]) RingSlot{};
  h->magic.store(kMagic, std::memory_order_release);
  return true;
}

const char* ring_check(const RingHeader& h, std::size_t mapped_bytes) {
  if (h.magic.load(std::memory_order_acquire) != kMagic) return "not a greenwave bus segment";
  if (h.version != kVersion) return "bus segment has another layout version";
  if (h.slot_size != sizeof(RingSlot)) return "bus segment has another slot size";
  if (ring_bytes(h.capacity) != mapped_bytes) return "bus segment size does not match its capacity";
  return "";
}

}  // namespace gw::hal::ring

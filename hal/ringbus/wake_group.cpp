#include "hal/ringbus/wake_group.hpp"

#include <linux/futex.h>
#include <sys/random.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <climits>
#include <cstring>
#include <new>

namespace gw::hal::ring {

void WakeGroup::ring() {
  // Bump first, then look for sleepers (both seq_cst): a reader announces itself in
  // `sleepers` before it snapshots `word`, so either this load sees it (and wakes it) or its
  // snapshot already holds the bumped value (and its FUTEX_WAIT returns at once).
  header_->word.fetch_add(1, std::memory_order_seq_cst);
  if (header_->sleepers.load(std::memory_order_seq_cst) == 0) return;
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&header_->word), process_shared_ ? FUTEX_WAKE : FUTEX_WAKE_PRIVATE,
          INT_MAX, nullptr, nullptr, 0);
}

void wake_group_init(void* memory, std::uint32_t token, bool process_shared) {
  (void)process_shared;  // the layout is the same; the futex ops differ (WakeGroup::process_shared)
  std::memset(memory, 0, sizeof(WakeGroupHeader));
  auto* h = new (memory) WakeGroupHeader;
  h->version = kWakeGroupVersion;
  h->token = token;
  h->word.store(0);
  h->sleepers.store(0);
  h->magic.store(kWakeGroupMagic, std::memory_order_release);
}

const char* wake_group_check(const WakeGroupHeader& h, std::size_t mapped_bytes) {
  if (mapped_bytes != sizeof(WakeGroupHeader)) return "wake group segment has another size";
  if (h.magic.load(std::memory_order_acquire) != kWakeGroupMagic) return "not a greenwave wake group segment";
  if (h.version != kWakeGroupVersion) return "wake group segment has another layout version";
  if (h.token == 0) return "wake group segment has no token";
  return "";
}

std::uint32_t new_wake_group_token() {
  std::uint32_t t = 0;
  while (t == 0) {
    if (getrandom(&t, sizeof t, 0) != static_cast<ssize_t>(sizeof t)) {
      timespec ts{};
      clock_gettime(CLOCK_MONOTONIC, &ts);
      t = static_cast<std::uint32_t>(ts.tv_nsec) ^ (static_cast<std::uint32_t>(getpid()) << 12);
    }
  }
  return t;
}

}  // namespace gw::hal::ring

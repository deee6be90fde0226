#include "hal/ringbus/ring_port.hpp"

#include <linux/futex.h>
#include <sched.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <climits>
#include <cstring>

namespace gw::hal::ring {
namespace {

constexpr std::uint64_t kFlagExtended = 0x01;
constexpr std::uint64_t kFlagRtr = 0x02;
constexpr std::uint64_t kFlagFd = 0x04;

std::uint64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

long futex(std::atomic<std::uint32_t>* word, int op, std::uint32_t value, const timespec* timeout) {
  return syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(word), op, value, timeout, nullptr, 0);
}

// futex_waitv(2) on two 32-bit words until an absolute CLOCK_MONOTONIC deadline: returns when
// either is woken, at once if either no longer holds its expected value (EAGAIN), or at the
// deadline (ETIMEDOUT).
long futex_wait_two(std::atomic<std::uint32_t>* a, std::uint32_t va, std::atomic<std::uint32_t>* b, std::uint32_t vb,
                    bool process_shared, std::uint64_t deadline_ns) {
#ifdef SYS_futex_waitv
  const std::uint32_t flags = FUTEX_32 | (process_shared ? 0U : static_cast<std::uint32_t>(FUTEX_PRIVATE_FLAG));
  futex_waitv w[2] = {};
  w[0].val = va;
  w[0].uaddr = reinterpret_cast<std::uintptr_t>(a);
  w[0].flags = flags;
  w[1].val = vb;
  w[1].uaddr = reinterpret_cast<std::uintptr_t>(b);
  w[1].flags = flags;
  timespec abs{};
  abs.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000ULL);
  abs.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000ULL);
  return syscall(SYS_futex_waitv, w, 2U, 0U, &abs, CLOCK_MONOTONIC);
#else
  (void)a, (void)va, (void)b, (void)vb, (void)process_shared, (void)deadline_ns;
  errno = ENOSYS;
  return -1;
#endif
}

// Whether this kernel has futex_waitv (Linux ≥ 5.16): an empty vector is refused with EINVAL
// there, ENOSYS elsewhere. Asked once per process.
bool have_futex_waitv() {
#ifdef SYS_futex_waitv
  static const bool have = syscall(SYS_futex_waitv, nullptr, 0U, 0U, nullptr, CLOCK_MONOTONIC) != 0 && errno != ENOSYS;
  return have;
#else
  return false;
#endif
}

// The ring's write lock: the robust process-shared mutex of a ubus ring, the spin lock of an
// in-process one (ring_layout.hpp).
class WriteGuard {
 public:
  WriteGuard(RingHeader* h, bool process_shared) : h_(h), shared_(process_shared) {
    if (shared_) {
      // EOWNERDEAD: the previous writer died inside the critical section. Its slot was never
      // published (write_seq is advanced last), so the ring is consistent; mark it so.
      if (pthread_mutex_lock(&h_->write_mutex) == EOWNERDEAD) pthread_mutex_consistent(&h_->write_mutex);
      return;
    }
    for (unsigned spins = 0; h_->write_lock.exchange(1, std::memory_order_acquire) != 0;) {
      while (h_->write_lock.load(std::memory_order_relaxed) != 0)
        if (++spins % 128 == 0) sched_yield();  // the holder may be switched out
    }
  }
  ~WriteGuard() {
    if (shared_) {
      pthread_mutex_unlock(&h_->write_mutex);
    } else {
      h_->write_lock.store(0, std::memory_order_release);
    }
  }
  WriteGuard(const WriteGuard&) = delete;
  WriteGuard& operator=(const WriteGuard&) = delete;

 private:
  RingHeader* h_;
  bool shared_;
};

std::uint64_t pack_header(const CanFrame& f) {
  const std::uint64_t flags = (f.extended ? kFlagExtended : 0) | (f.rtr ? kFlagRtr : 0) | (f.fd ? kFlagFd : 0);
  return std::uint64_t{f.id} | (std::uint64_t{f.len} << 32) | (flags << 40) | (std::uint64_t{f.fd_flags} << 48);
}

// Payload byte b is bits 8·(b % 8).. of word b / 8 (bytes past len are 0): on a
// little-endian host that is the bytes' own order, so the words are copied whole.
std::uint64_t pack_word(const CanFrame& f, std::size_t w) {
  const std::size_t n = f.len - w * 8 < 8 ? f.len - w * 8 : 8;
  std::uint64_t v = 0;
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(&v, f.data + w * 8, n);
  } else {
    for (std::size_t b = 0; b < n; ++b) v |= std::uint64_t{f.data[w * 8 + b]} << (8 * b);
  }
  return v;
}

void unpack_words(const std::uint64_t* words, std::size_t len, std::uint8_t* data) {
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(data, words, len);
  } else {
    for (std::size_t i = 0; i < len; ++i) data[i] = static_cast<std::uint8_t>(words[i / 8] >> (8 * (i % 8)));
  }
}

}  // namespace

RingPort::RingPort(std::shared_ptr<RingMemory> memory, std::shared_ptr<WakeGroup> group)
    : memory_(std::move(memory)),
      group_(std::move(group)),
      header_(memory_->header()),
      slots_(memory_->slots()),
      uid_(header_->next_node_uid.fetch_add(1)),
      cursor_(header_->write_seq.load(std::memory_order_acquire)) {}

RingPort::~RingPort() {
  flush_wakes();  // no reader stays asleep on a wake this port deferred
  release_wake_slot();
}

void RingPort::defer_wakes(bool on) {
  deferring_ = on;
  if (!on) flush_wakes();
}

void RingPort::flush_wakes() {
  if (group_) group_->flush();
}

void RingPort::release_wake_slot() {
  if (wake_slot_ < 0) return;
  header_->wake[wake_slot_].owner.store(0, std::memory_order_seq_cst);
  wake_slot_ = -1;
}

void RingPort::apply_wakeup_filter() {
  if (!has_wakeup_filter()) {
    release_wake_slot();
    return;
  }
  if (wake_slot_ < 0) {
    for (std::uint32_t i = 0; i < kWakeSlots && wake_slot_ < 0; ++i) {
      std::uint32_t free = 0;
      if (header_->wake[i].owner.compare_exchange_strong(free, uid_, std::memory_order_seq_cst))
        wake_slot_ = static_cast<int>(i);
    }
    if (wake_slot_ < 0) return;  // all taken: this port wakes on every frame
  }
  WakeSlot& w = header_->wake[wake_slot_];
  w.id.store(wakeup_filter().id, std::memory_order_relaxed);
  w.mask.store(wakeup_filter().mask, std::memory_order_relaxed);
  w.group.store(group_ && have_futex_waitv() ? group_->token() : 0U, std::memory_order_relaxed);
  w.sleeping.store(0, std::memory_order_seq_cst);
}

Status RingPort::send(const CanFrame& frame) {
  if (validate_frame(frame) != FrameError::none) {
    ++errors_.dropped;
    return Status::invalid_frame;
  }
  const std::size_t words = (frame.len + 7U) / 8U;
  {
    WriteGuard lock(header_, memory_->process_shared());
    const std::uint64_t seq = header_->write_seq.load(std::memory_order_relaxed);
    RingSlot& slot = slots_[seq % header_->capacity];
    // Seqlock write (Boehm, "Can seqlocks get along with programming language memory
    // models?", 2012): mark, fence, payload, then publish the new sequence.
    slot.seq.store(kSlotWriting, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    slot.header.store(pack_header(frame), std::memory_order_relaxed);
    slot.sender.store(uid_, std::memory_order_relaxed);
    for (std::size_t w = 0; w < words; ++w) slot.data[w].store(pack_word(frame, w), std::memory_order_relaxed);
    slot.seq.store(seq + 1, std::memory_order_release);
    // The publication: seq_cst, so that it comes before the loads of the sleeper counts
    // below in the single total order that the readers' announce-then-recheck is in. The
    // futex word only has to change before the wake-up call (futex(2): the kernel orders
    // its read of the word against the wake), so it needs no fence of its own.
    header_->write_seq.store(seq + 1, std::memory_order_seq_cst);
    header_->futex_seq.store(static_cast<std::uint32_t>(seq + 1), std::memory_order_relaxed);
  }
  if (header_->sleepers.load(std::memory_order_seq_cst) != 0) {
    const int op = memory_->process_shared() ? FUTEX_WAKE : FUTEX_WAKE_PRIVATE;
    futex(&header_->futex_seq, op, INT_MAX, nullptr);
  }
  if (header_->filtered_sleepers.load(std::memory_order_seq_cst) != 0) wake_filtered(frame);
  return Status::ok;
}

void RingPort::wake_filtered(const CanFrame& frame) {
  const std::uint32_t raw = raw_can_id(frame);
  for (std::uint32_t i = 0; i < kWakeSlots; ++i) {
    WakeSlot& w = header_->wake[i];
    const std::uint32_t owner = w.owner.load(std::memory_order_seq_cst);
    if (owner == 0 || (owner == uid_ && !receive_own()) || w.sleeping.load(std::memory_order_seq_cst) == 0) continue;
    const std::uint32_t mask = w.mask.load(std::memory_order_relaxed);
    if ((raw & mask) != (w.id.load(std::memory_order_relaxed) & mask)) continue;
    if (deferring_ && group_ && w.group.load(std::memory_order_relaxed) == group_->token()) {
      group_->mark_pending();  // the reader sleeps on the group's word too: the flush wakes it
      continue;
    }
    w.futex_word.fetch_add(1, std::memory_order_seq_cst);
    const int op = memory_->process_shared() ? FUTEX_WAKE : FUTEX_WAKE_PRIVATE;
    futex(&w.futex_word, op, INT_MAX, nullptr);
  }
}

bool RingPort::wake_frame_unread() const {
  const std::uint32_t capacity = header_->capacity;
  const std::uint64_t written = header_->write_seq.load(std::memory_order_seq_cst);
  if (written - cursor_ > capacity) return true;  // lapped: let receive() count the overrun
  const CanFilter& f = wakeup_filter();
  for (std::uint64_t q = cursor_; q < written; ++q) {
    const RingSlot& slot = slots_[q % capacity];
    const std::uint64_t s1 = slot.seq.load(std::memory_order_acquire);
    const std::uint64_t hdr = slot.header.load(std::memory_order_relaxed);
    const std::uint32_t sender = slot.sender.load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    if (s1 != q + 1 || slot.seq.load(std::memory_order_relaxed) != s1) return true;  // being overwritten
    if (sender == uid_ && !receive_own()) continue;
    CanFrame probe{};
    probe.id = static_cast<std::uint32_t>(hdr);
    const auto flags = static_cast<std::uint8_t>(hdr >> 40);
    probe.extended = (flags & kFlagExtended) != 0;
    probe.rtr = (flags & kFlagRtr) != 0;
    if (f.matches(probe)) return true;
  }
  return false;
}

bool RingPort::next_published(CanFrame& frame, std::uint32_t& sender) {
  const std::uint32_t capacity = header_->capacity;
  for (;;) {
    const std::uint64_t written = header_->write_seq.load(std::memory_order_acquire);
    if (cursor_ == written) return false;
    if (written - cursor_ > capacity) {  // lapped: the oldest frames are gone
      errors_.rx_overruns += static_cast<std::uint32_t>(written - capacity - cursor_);
      cursor_ = written - capacity;
    }
    RingSlot& slot = slots_[cursor_ % capacity];
    const std::uint64_t s1 = slot.seq.load(std::memory_order_acquire);
    const std::uint64_t hdr = slot.header.load(std::memory_order_relaxed);
    sender = slot.sender.load(std::memory_order_relaxed);
    if (sender == uid_ && !receive_own() && s1 == cursor_ + 1) {
      // This port's own frame, which receive() would skip: step over it without reading the
      // payload (if the slot was overwritten meanwhile, the sender read may be torn: then the
      // seqlock check below takes the general path).
      std::atomic_thread_fence(std::memory_order_acquire);
      if (slot.seq.load(std::memory_order_relaxed) == s1) {
        ++cursor_;
        continue;
      }
    }
    const auto len = static_cast<std::uint8_t>(hdr >> 32);
    std::uint64_t words[8] = {};
    const std::size_t n = len <= 64 ? (len + 7U) / 8U : 0;
    for (std::size_t w = 0; w < n; ++w) words[w] = slot.data[w].load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);
    const std::uint64_t s2 = slot.seq.load(std::memory_order_relaxed);
    if (s1 != cursor_ + 1 || s2 != s1) {  // overwritten while we read it
      ++errors_.rx_overruns;
      ++cursor_;
      continue;
    }
    ++cursor_;
    frame = CanFrame{};
    frame.id = static_cast<std::uint32_t>(hdr);
    frame.len = len;
    const auto flags = static_cast<std::uint8_t>(hdr >> 40);
    frame.extended = (flags & kFlagExtended) != 0;
    frame.rtr = (flags & kFlagRtr) != 0;
    frame.fd = (flags & kFlagFd) != 0;
    frame.fd_flags = static_cast<std::uint8_t>(hdr >> 48);
    unpack_words(words, len < 64 ? len : 64, frame.data);
    return true;
  }
}

bool RingPort::sleep_on_wake_slot(WakeSlot& w, std::uint32_t seen_slot, std::uint32_t seen_group,
                                  std::uint64_t timeout_ns, std::uint64_t deadline_ns) {
  if (w.group.load(std::memory_order_relaxed) != 0)
    return !(futex_wait_two(&w.futex_word, seen_slot, &group_->header()->word, seen_group, memory_->process_shared(),
                            deadline_ns) < 0 &&
             errno == ETIMEDOUT);
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(timeout_ns / 1'000'000'000ULL);
  ts.tv_nsec = static_cast<long>(timeout_ns % 1'000'000'000ULL);
  const int op = memory_->process_shared() ? FUTEX_WAIT : FUTEX_WAIT_PRIVATE;
  return !(futex(&w.futex_word, op, seen_slot, &ts) != 0 && errno == ETIMEDOUT);
}

void RingPort::wait_for_publish(std::uint64_t timeout_ns, std::uint64_t deadline_ns) {
  if (wake_slot_ >= 0) {
    // The same protocol on this port's WakeSlot: announce, snapshot, re-check, sleep. The
    // re-check scans the unread frames for one that passes the filter, so a wake frame
    // published before `sleeping` was visible is never slept through. A writer publishes
    // before it reads `filtered_sleepers` and `sleeping` (all seq_cst), so either it sees
    // us asleep or our re-check sees its frame. Having seen us, it either bumps the slot's
    // word and wakes it, or (deferring on our group) marks the group pending, and its flush
    // bumps the group's word before it reads the group's `sleepers`, which we raised before
    // our snapshot of that word: so the flush either finds us counted and wakes the group,
    // or our snapshot is already stale and the wait returns at once.
    WakeSlot& w = header_->wake[wake_slot_];
    const bool grouped = w.group.load(std::memory_order_relaxed) != 0;
    w.sleeping.store(1, std::memory_order_seq_cst);
    header_->filtered_sleepers.fetch_add(1, std::memory_order_seq_cst);
    if (grouped) group_->header()->sleepers.fetch_add(1, std::memory_order_seq_cst);
    const std::uint32_t seen_slot = w.futex_word.load(std::memory_order_seq_cst);
    const std::uint32_t seen_group = grouped ? group_->header()->word.load(std::memory_order_seq_cst) : 0U;
    if (!wake_frame_unread()) {
      sleeps_.fetch_add(1, std::memory_order_relaxed);
      if (!sleep_on_wake_slot(w, seen_slot, seen_group, timeout_ns, deadline_ns))
        wait_timeouts_.fetch_add(1, std::memory_order_relaxed);
    }
    if (grouped) group_->header()->sleepers.fetch_sub(1, std::memory_order_seq_cst);
    header_->filtered_sleepers.fetch_sub(1, std::memory_order_seq_cst);
    w.sleeping.store(0, std::memory_order_seq_cst);
    return;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(timeout_ns / 1'000'000'000ULL);
  ts.tv_nsec = static_cast<long>(timeout_ns % 1'000'000'000ULL);
  // Order matters: announce the sleeper, snapshot the futex word, then re-check the ring.
  // A writer publishes before it reads `sleepers`, so either it sees us and wakes us, or
  // we see its frame (or a changed futex word, and FUTEX_WAIT returns at once).
  header_->sleepers.fetch_add(1, std::memory_order_seq_cst);
  const std::uint32_t seen = header_->futex_seq.load(std::memory_order_seq_cst);
  if (header_->write_seq.load(std::memory_order_seq_cst) == cursor_) {
    const int op = memory_->process_shared() ? FUTEX_WAIT : FUTEX_WAIT_PRIVATE;
    sleeps_.fetch_add(1, std::memory_order_relaxed);
    if (futex(&header_->futex_seq, op, seen, &ts) != 0 && errno == ETIMEDOUT) wait_timeouts_.fetch_add(1, std::memory_order_relaxed);
  }
  header_->sleepers.fetch_sub(1, std::memory_order_seq_cst);
}

Status RingPort::receive(CanFrame& frame, std::uint64_t timeout_us) {
  // The deadline is taken when the ring first has nothing to give: a receive that finds its
  // frame waiting (most of them, in lockstep) reads no clock.
  std::uint64_t deadline = 0;
  for (;;) {
    std::uint32_t sender = 0;
    while (next_published(frame, sender)) {
      if (sender == uid_ && !receive_own()) continue;
      if (validate_frame(frame) != FrameError::none) {
        ++errors_.dropped;
        continue;
      }
      if (accepts(frame)) return Status::ok;
    }
    if (timeout_us == 0) return Status::timeout;
    const std::uint64_t now = monotonic_ns();
    if (deadline == 0) {
      deadline = now + timeout_us * 1000ULL;
    } else if (now >= deadline) {
      return Status::timeout;
    }
    wait_for_publish(deadline - now, deadline);
  }
}

CanErrorState RingPort::error_state() const { return errors_; }

}  // namespace gw::hal::ring

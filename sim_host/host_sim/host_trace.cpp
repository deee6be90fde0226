#include "sim_host/host_sim/host_trace.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <climits>
#include <cstring>

namespace gw::sim {

namespace {

// The writer also wakes by itself this often, so that a real-time run's logs never lag far.
constexpr long kWriterPollNs = 100'000'000;
// The host waits this long between looks at a full ring.
constexpr long kFullRingWaitNs = 50'000;

long futex(std::atomic<std::uint32_t>* word, int op, std::uint32_t value, const timespec* timeout) {
  return syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(word), op, value, timeout, nullptr, 0);
}

}  // namespace

HostTrace::HostTrace(const std::vector<std::string>& paths, const std::vector<std::string>& ifaces)
    : ring_(std::make_unique<Record[]>(kRingRecords)) {
  for (std::size_t k = 0; k < paths.size(); ++k) {
    writers_.push_back(std::make_unique<trace::CandumpWriter>(paths[k], k < ifaces.size() ? ifaces[k] : std::string()));
    if (!writers_.back()->ok() && !failed()) fail(writers_.back()->error());
  }
  writer_ = std::thread([this] { writer_loop(); });
}

HostTrace::~HostTrace() { finish(); }

void HostTrace::fail(std::string e) {
  if (failed_.load(std::memory_order_relaxed)) return;
  error_ = std::move(e);
  failed_.store(true, std::memory_order_release);
}

void HostTrace::wake_writer() {
  wake_word_.fetch_add(1, std::memory_order_seq_cst);
  futex(&wake_word_, FUTEX_WAKE_PRIVATE, 1, nullptr);
}

void HostTrace::record(std::size_t k, std::uint64_t ts_us, const hal::CanFrame& f) {
  const std::uint64_t h = head_.load(std::memory_order_relaxed);
  const std::size_t len = f.len <= hal::CanFrame::kMaxFdLen ? f.len : hal::CanFrame::kMaxFdLen;
  const std::size_t count = records_for(len);
  // The writer's position is read again only when the ring looks full from the last one
  // read: tail_ is the writer's cache line, and reading it per record would pull that line
  // across cores every time the writer moves it.
  while (h + count - tail_seen_ > kRingRecords) {
    tail_seen_ = tail_.load(std::memory_order_acquire);
    if (h + count - tail_seen_ <= kRingRecords) break;
    wake_writer();  // the writer is a whole ring behind
    const timespec ts{0, kFullRingWaitNs};
    nanosleep(&ts, nullptr);
  }
  Record& r = ring_[h % kRingRecords];
  r.ts_us = ts_us;
  r.id = f.id;
  r.channel = static_cast<std::uint16_t>(k);
  r.len = static_cast<std::uint8_t>(len);
  r.flags = static_cast<std::uint8_t>((f.extended ? kExtended : 0) | (f.rtr ? kRtr : 0) | (f.fd ? kFd : 0));
  r.fd_flags = f.fd_flags;
  std::memcpy(r.data, f.data, payload_in(len, 0));
  for (std::size_t c = 1; c < count; ++c)
    std::memcpy(&ring_[(h + c) % kRingRecords], f.data + payload_at(c), payload_in(len, c));
  const std::uint64_t next = h + count;
  head_.store(next, std::memory_order_release);
  // Once per kWakeCheckRecords records: wake a sleeping writer once a quarter of the ring is
  // waiting. Dekker pairing with writer_loop: head_ is stored before the fence and
  // writer_asleep_ read after it; the writer stores writer_asleep_ before it reads head_
  // (both seq_cst). A writer going to sleep either sees the records or is seen asleep here.
  if ((h & ~(kWakeCheckRecords - 1)) != (next & ~(kWakeCheckRecords - 1))) {
    std::atomic_thread_fence(std::memory_order_seq_cst);
    if (writer_asleep_.load(std::memory_order_relaxed)) {
      tail_seen_ = tail_.load(std::memory_order_relaxed);
      if (next - tail_seen_ >= kRingRecords / 4) wake_writer();
    }
  }
}

std::size_t HostTrace::unpack(std::uint64_t t, std::uint64_t& ts_us, std::size_t& channel, hal::CanFrame& f) const {
  const Record& r = ring_[t % kRingRecords];
  ts_us = r.ts_us;
  channel = r.channel;
  f.id = r.id;
  f.len = r.len;
  f.extended = (r.flags & kExtended) != 0;
  f.rtr = (r.flags & kRtr) != 0;
  f.fd = (r.flags & kFd) != 0;
  f.fd_flags = r.fd_flags;
  std::memcpy(f.data, r.data, payload_in(r.len, 0));
  const std::size_t count = records_for(r.len);
  for (std::size_t c = 1; c < count; ++c)
    std::memcpy(f.data + payload_at(c), &ring_[(t + c) % kRingRecords], payload_in(r.len, c));
  return count;
}

void HostTrace::writer_loop() {
  for (;;) {
    std::uint64_t t = tail_.load(std::memory_order_relaxed);
    const std::uint64_t h = head_.load(std::memory_order_acquire);
    for (std::uint64_t room = t + kTailPublishRecords; t != h;) {
      std::uint64_t ts_us = 0;
      std::size_t channel = 0;
      hal::CanFrame f;
      t += unpack(t, ts_us, channel, f);
      auto& w = *writers_[channel];
      if (w.ok()) {
        w.record(ts_us, f);
        if (!w.ok()) fail(w.error());
      }
      if (t >= room) {  // room for the host early
        tail_.store(t, std::memory_order_release);
        room = t + kTailPublishRecords;
      }
    }
    tail_.store(t, std::memory_order_release);
    if (stop_.load(std::memory_order_acquire) && head_.load(std::memory_order_acquire) == t) break;
    const std::uint32_t seen = wake_word_.load(std::memory_order_seq_cst);
    writer_asleep_.store(true, std::memory_order_seq_cst);
    if (head_.load(std::memory_order_seq_cst) == t && !stop_.load(std::memory_order_seq_cst)) {
      const timespec ts{0, kWriterPollNs};
      futex(&wake_word_, FUTEX_WAIT_PRIVATE, seen, &ts);
      wakeups_.fetch_add(1, std::memory_order_relaxed);
    }
    writer_asleep_.store(false, std::memory_order_seq_cst);
  }
  for (auto& w : writers_) {
    if (w->ok() && !w->close()) fail(w->error());
  }
}

void HostTrace::finish() {
  if (finished_) return;
  finished_ = true;
  stop_.store(true, std::memory_order_seq_cst);
  wake_writer();
  if (writer_.joinable()) writer_.join();
}

}  // namespace gw::sim

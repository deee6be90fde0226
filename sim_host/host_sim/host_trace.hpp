// The host's candump logs, one per channel, written off the lockstep's critical path: the host
// thread appends each frame it sends or receives as one to three 32-byte binary records (a
// classic frame takes one) to a single-producer / single-consumer ring, and a writer thread
// drains the ring into the channels' CandumpWriters (text formatted in place, written in
// 64 KiB chunks). The host thread neither formats nor calls write(2), and allocates nothing
// per frame; it wakes the writer only when the ring is a quarter full (not once per frame or
// tick), and waits only if the writer has fallen a whole ring behind; it reads the writer's
// position only then. Lines stay in each channel's order, since one thread produces them all.
// A write that fails (a full disk) is reported by failed()/error() at the host's next check,
// with the log cut back to whole lines (CandumpWriter).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "hal/can_frame.hpp"
#include "sim_host/trace/candump_writer.hpp"

namespace gw::sim {

class HostTrace {
 public:
  // Records in the ring (4 MiB): at 20 vehicles (≈ 300 frames a tick) a quarter of it is
  // ≈ 110 ticks of frames. Each wake-up of the writer costs the host a system call and sets
  // the writer's burst of work beside it; paper-II inproc ran x251, x262, x273 and x274 with
  // rings of 2^14 to 2^17 records, the same from there on.
  static constexpr std::size_t kRingRecords = std::size_t{1} << 17;
  // The host looks whether to wake the writer once per this many records (a power of two,
  // well below a quarter of the ring).
  static constexpr std::size_t kWakeCheckRecords = 256;

  // Opens (truncates) paths[k] for channel k, with ifaces[k] in its lines. On a file that
  // cannot be opened, failed() is true and error() names it.
  HostTrace(const std::vector<std::string>& paths, const std::vector<std::string>& ifaces);
  ~HostTrace();  // finish()
  HostTrace(const HostTrace&) = delete;
  HostTrace& operator=(const HostTrace&) = delete;

  // Host thread only: one frame on channel k at log time ts_us.
  void record(std::size_t k, std::uint64_t ts_us, const hal::CanFrame& f);
  // Everything recorded is written and the files are closed; the writer thread is joined.
  // Idempotent. failed()/error() are final after it.
  void finish();
  bool failed() const { return failed_.load(std::memory_order_acquire); }
  // "" while !failed().
  std::string error() const { return failed() ? error_ : std::string(); }
  // Writer wake-ups so far (for the benchmark's account of wake-ups per tick).
  std::uint64_t writer_wakeups() const { return wakeups_.load(std::memory_order_relaxed); }

 private:
  // One frame: a head record with the first kHeadBytes of the payload, then as many
  // continuation records (kRecordBytes of payload each) as the rest needs — none for a
  // classic frame, two for a 64-byte FD frame. Half a cache line each: the host writes and
  // the writer reads a third of the memory a whole CanFrame per record would take, and on a
  // virtual machine every line that crosses between the two CPUs costs both.
  static constexpr std::size_t kRecordBytes = 32;
  static constexpr std::size_t kHeadBytes = 15;
  struct alignas(kRecordBytes) Record {
    std::uint64_t ts_us;
    std::uint32_t id;
    std::uint16_t channel;
    std::uint8_t len;
    std::uint8_t flags;     // kExtended | kRtr | kFd
    std::uint8_t fd_flags;
    std::uint8_t data[kHeadBytes];
  };
  static_assert(sizeof(Record) == kRecordBytes);
  static constexpr std::uint8_t kExtended = 1, kRtr = 2, kFd = 4;
  // Records a frame of len bytes takes.
  static constexpr std::size_t records_for(std::size_t len) {
    return len <= kHeadBytes ? 1 : 1 + (len - kHeadBytes + kRecordBytes - 1) / kRecordBytes;
  }
  // Where record c of a frame (0 = the head) starts in its payload, and how many of a
  // len-byte payload's bytes it holds.
  static constexpr std::size_t payload_at(std::size_t c) { return c == 0 ? 0 : kHeadBytes + (c - 1) * kRecordBytes; }
  static constexpr std::size_t payload_in(std::size_t len, std::size_t c) {
    const std::size_t most = c == 0 ? kHeadBytes : kRecordBytes;
    return len - payload_at(c) < most ? len - payload_at(c) : most;
  }
  // The writer gives the host back room once per this many records drained.
  static constexpr std::size_t kTailPublishRecords = 256;
  // Writer side: the frame whose head record is at ring index t; returns its record count.
  std::size_t unpack(std::uint64_t t, std::uint64_t& ts_us, std::size_t& channel, hal::CanFrame& f) const;
  void writer_loop();
  void wake_writer();
  void fail(std::string e);

  std::vector<std::unique_ptr<trace::CandumpWriter>> writers_;
  std::unique_ptr<Record[]> ring_;
  alignas(64) std::atomic<std::uint64_t> head_{0};  // next record the host writes
  alignas(64) std::atomic<std::uint64_t> tail_{0};  // next record the writer reads
  alignas(64) std::uint64_t tail_seen_ = 0;          // host thread: tail_ when it last read it
  alignas(64) std::atomic<std::uint32_t> wake_word_{0};  // futex the writer sleeps on
  std::atomic<bool> writer_asleep_{false};
  std::atomic<bool> stop_{false};
  std::atomic<bool> failed_{false};
  std::atomic<std::uint64_t> wakeups_{0};
  std::string error_;  // set once, before failed_
  std::thread writer_;
  bool finished_ = false;
};

}  // namespace gw::sim

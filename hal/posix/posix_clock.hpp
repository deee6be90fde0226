// The real-time clock backend on POSIX: CLOCK_MONOTONIC, absolute-deadline sleeps, and a
// release every base period (the lockstep backend is hal/lockstep/lockstep_clock.hpp).
#pragma once

#include <cstdint>

#include "hal/clock.hpp"

namespace gw::hal {

std::uint64_t monotonic_raw_now_ns();   // CLOCK_MONOTONIC_RAW
std::uint64_t thread_cpu_now_ns();      // CLOCK_THREAD_CPUTIME_ID

// now_ns() is CLOCK_MONOTONIC; sleep_until_ns() is clock_nanosleep(TIMER_ABSTIME), so a
// periodic task released at k·T does not accumulate drift (retried on EINTR).
// With period_ns > 0, wait_release() releases at k·period_ns from the first call: absolute,
// no drift. A release that comes when a whole period has already passed since the one it
// follows is dropped (counted in skipped_releases()) rather than run back to back; release
// numbers count the releases handed out. With period_ns = 0 (measurement only) there are no
// releases.
class PosixClock final : public Clock {
 public:
  explicit PosixClock(std::uint64_t period_ns = 0) : period_ns_(period_ns) {}

  std::uint64_t now_ns() const override;
  bool sleep_until_ns(std::uint64_t deadline_ns) override;
  Wake wait_release(Release& r, std::uint64_t timeout_us) override;
  bool idle_until_ns(std::uint64_t t_ns, std::uint64_t margin_ns) override;
  bool free_running() const override { return true; }
  std::uint64_t monotonic_raw_ns() const override { return monotonic_raw_now_ns(); }
  // Moves the checkpoint of the thread's open CpuWindow, if any, to this read.
  std::uint64_t thread_cpu_time_ns() const override;
  // The checkpoint of the thread's open CpuWindow; without one, both clocks now.
  CpuMark cpu_mark() const override;

  // Real time in one process beside the host (inproc runs): a release now, numbered after
  // the previous one, outside any schedule.
  Release release_now() { return Release{released_++, now_ns()}; }
  std::uint64_t skipped_releases() const { return skipped_; }

 private:
  // The release that follows the last one handed out (or the first: one period from now).
  std::uint64_t next_release_ns();

  std::uint64_t period_ns_;
  bool started_ = false;
  bool handed_out_ = false;  // next_ was handed out: the following one is due next
  std::uint64_t next_ = 0;
  std::uint64_t released_ = 0;
  std::uint64_t skipped_ = 0;
};

// A CPU-time window on the calling thread, for as long as the object lives (one per thread
// at a time). CLOCK_THREAD_CPUTIME_ID has no vDSO path: every read is a system call, which on
// a virtual machine costs more than a short control release. While a window is open,
// PosixClock::cpu_mark() on this thread returns the window's checkpoint instead of reading
// the CPU clock, and every PosixClock::thread_cpu_time_ns() on it moves the checkpoint to
// that read. The scheduler reads the CPU time only at the end of a span longer than
// kStolenTimeThresholdNs, so a thread that runs many short spans back to back pays one read
// per window instead of one per span. What that does to the label (docs/profiling.md
// "Preemption label"): a span that lost time is always labelled; a long span can also be
// labelled for time the thread lost since the checkpoint but before the span began — at most
// the first long span after such a loss, since its read moves the checkpoint past it.
// Open a window only where the thread does not sleep between the spans it covers (a sleep
// is lost time too): the host thread of an inproc run around its EcuNodes' service.
class CpuWindow {
 public:
  CpuWindow();   // reads both clocks: the checkpoint
  ~CpuWindow();  // the thread's previous window (or none) again
  CpuWindow(const CpuWindow&) = delete;
  CpuWindow& operator=(const CpuWindow&) = delete;

 private:
  bool was_open_;
  CpuMark was_;
};

}  // namespace gw::hal

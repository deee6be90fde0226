// The clock interface the scheduler runs on (docs/architecture.md "Clocks"). now_ns() is the
// scheduler's time base and wait_release() hands out the task table's releases; the
// firmware runs whatever release it is given and never asks how time is made. Two backends:
// hal/posix (real time: CLOCK_MONOTONIC, a release every base period) and hal/lockstep (the
// host's SimSync frame is the release and steps time by one base period). monotonic_raw_ns()
// and thread_cpu_time_ns() measure execution time on the host whatever the backend
// (in lockstep, simulated time hides CPU cost).
#pragma once

#include <cstdint>

namespace gw::hal {

// One release of the task table's base period.
struct Release {
  std::uint64_t index = 0;    // release number: which tasks are due (firmware/scheduler/task_table.hpp)
  std::uint64_t time_ns = 0;  // nominal release time on the now_ns() time base
};

// A checkpoint of the measurement clocks: the host time and the calling thread's CPU time,
// read together at one moment (Clock::cpu_mark).
struct CpuMark {
  std::uint64_t raw_ns = 0;  // monotonic_raw_ns()
  std::uint64_t cpu_ns = 0;  // thread_cpu_time_ns()
};

// What wait_release() woke up for.
enum class Wake : std::uint8_t {
  none,     // the timeout passed: nothing to do (the caller checks its stop flag and retries)
  frames,   // frames are waiting but no release is due yet: drain them, run no task
  release,  // a release is due (Release filled in): drain the frames, then run the tasks
};

class Clock {
 public:
  virtual ~Clock() = default;
  // Scheduler time base in ns since an arbitrary epoch.
  virtual std::uint64_t now_ns() const = 0;
  // Blocks until now_ns() >= deadline_ns (absolute, so periodic release does not drift).
  // Returns false if the wait was abandoned.
  virtual bool sleep_until_ns(std::uint64_t deadline_ns) = 0;
  // Blocks up to timeout_us (0 = poll) for the next release. A backend without its own
  // release schedule (a measurement fake) never releases.
  virtual Wake wait_release(Release& r, std::uint64_t timeout_us) {
    (void)r;
    (void)timeout_us;
    return Wake::none;
  }
  // Between releases: sleeps until t_ns and returns true if t_ns + margin_ns is still before
  // the next release; returns false at once otherwise. Idle time between releases exists
  // only on a free-running clock; a stepped clock (lockstep) has none and always says false.
  virtual bool idle_until_ns(std::uint64_t t_ns, std::uint64_t margin_ns) {
    (void)t_ns;
    (void)margin_ns;
    return false;
  }
  // True when now_ns() runs on while the tasks execute (real time): releases can start
  // late (jitter), tasks can finish late (deadlines) and the time left before the next
  // release can be filled with work. False when time is stepped from outside, release by
  // release (lockstep): it stands still during a release, so work per release is bounded by
  // counts, and there is neither jitter nor a deadline to miss.
  virtual bool free_running() const = 0;
  // Host clocks for measurement only: CLOCK_MONOTONIC_RAW (not slewed by NTP) and the
  // calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID).
  virtual std::uint64_t monotonic_raw_ns() const = 0;
  virtual std::uint64_t thread_cpu_time_ns() const = 0;
  // The checkpoint a measured span's lost time is counted from (docs/profiling.md
  // "Preemption label"): the host time and the thread's CPU time at a moment no later than
  // now on the calling thread. The thread lost time between the checkpoint and a later
  // moment t when (t − raw_ns) exceeds (CPU time at t − cpu_ns). Here: both clocks, now. A
  // platform may return an earlier checkpoint it holds for the thread (hal/posix
  // CpuWindow), which spares the CPU-time read; the label is then never missed, and a span
  // can be labelled for time lost after the checkpoint but before the span began.
  virtual CpuMark cpu_mark() const {
    const std::uint64_t cpu = thread_cpu_time_ns();  // first: the read is outside what follows
    return CpuMark{monotonic_raw_ns(), cpu};
  }
};

}  // namespace gw::hal

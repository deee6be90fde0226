// The clock interface the scheduler runs on (SPEC 3.2). now_ns() is the scheduler's time
// base — CLOCK_MONOTONIC in real time, host-driven in lockstep — while monotonic_raw_ns()
// and thread_cpu_time_ns() measure execution time on the host whatever the mode
// (STYLE 10: in lockstep, simulated time hides CPU cost).
#pragma once

#include <cstdint>

namespace gw::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  // Scheduler time base in ns since an arbitrary epoch.
  virtual std::uint64_t now_ns() const = 0;
  // Blocks until now_ns() >= deadline_ns (absolute, so periodic release does not drift).
  // Returns false if the wait was abandoned (e.g. the lockstep master went away).
  virtual bool sleep_until_ns(std::uint64_t deadline_ns) = 0;
  // Host clocks for measurement only: CLOCK_MONOTONIC_RAW (not slewed by NTP) and the
  // calling thread's CPU time (CLOCK_THREAD_CPUTIME_ID).
  virtual std::uint64_t monotonic_raw_ns() const = 0;
  virtual std::uint64_t thread_cpu_time_ns() const = 0;
  // Involuntary context switches of the calling thread so far (POSIX: getrusage
  // RUSAGE_THREAD, ru_nivcsw), read around each task release so that a release during which
  // the OS took the CPU away is labelled "preempted". A platform that cannot tell returns 0
  // (no release is ever labelled preempted).
  virtual std::uint64_t involuntary_switches() const { return 0; }
};

}  // namespace gw::hal

// Clock backends on POSIX: real time (CLOCK_MONOTONIC, absolute-deadline sleeps) and
// lockstep (time moves only when the host's sync frame says so).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>

#include "hal/clock.hpp"

namespace gw::hal {

std::uint64_t monotonic_raw_now_ns();   // CLOCK_MONOTONIC_RAW
std::uint64_t thread_cpu_now_ns();      // CLOCK_THREAD_CPUTIME_ID
std::uint64_t thread_involuntary_switches();  // getrusage(RUSAGE_THREAD).ru_nivcsw

// Real time: now_ns() is CLOCK_MONOTONIC; sleep_until_ns() is clock_nanosleep(TIMER_ABSTIME),
// so a periodic task released at k·T does not accumulate drift (retried on EINTR).
class PosixClock final : public Clock {
 public:
  std::uint64_t now_ns() const override;
  bool sleep_until_ns(std::uint64_t deadline_ns) override;
  std::uint64_t monotonic_raw_ns() const override { return monotonic_raw_now_ns(); }
  std::uint64_t thread_cpu_time_ns() const override { return thread_cpu_now_ns(); }
  std::uint64_t involuntary_switches() const override { return thread_involuntary_switches(); }
};

// Lockstep: now_ns() is the last time the host released (advance_to). sleep_until_ns()
// waits until advance_to() reaches the deadline. If a pump is set, the sleeping thread
// itself calls it repeatedly (e.g. to read the bus and call advance_to on a sync frame),
// so a single-threaded ECU needs no second thread; the pump returns false to give up.
// Otherwise sleep_until_ns() blocks on a condition variable until another thread advances
// time or calls shutdown(). Time never moves backwards: advance_to(t < now) is ignored.
class LockstepClock final : public Clock {
 public:
  using Pump = std::function<bool()>;

  explicit LockstepClock(std::uint64_t start_ns = 0) : now_(start_ns) {}
  void set_pump(Pump pump) { pump_ = std::move(pump); }

  void advance_to(std::uint64_t ns);
  void shutdown();  // wakes sleepers; they return false

  std::uint64_t now_ns() const override;
  bool sleep_until_ns(std::uint64_t deadline_ns) override;
  std::uint64_t monotonic_raw_ns() const override { return monotonic_raw_now_ns(); }
  std::uint64_t thread_cpu_time_ns() const override { return thread_cpu_now_ns(); }
  std::uint64_t involuntary_switches() const override { return thread_involuntary_switches(); }

 private:
  mutable std::mutex mutex_;
  std::condition_variable advanced_;
  std::uint64_t now_;
  bool shutdown_ = false;
  Pump pump_;
};

}  // namespace gw::hal

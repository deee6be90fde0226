#include "hal/posix/posix_clock.hpp"

#include <sys/resource.h>
#include <time.h>

#include <cerrno>

namespace gw::hal {
namespace {

std::uint64_t read_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

}  // namespace

std::uint64_t monotonic_raw_now_ns() { return read_clock(CLOCK_MONOTONIC_RAW); }
std::uint64_t thread_cpu_now_ns() { return read_clock(CLOCK_THREAD_CPUTIME_ID); }

std::uint64_t thread_involuntary_switches() {
  rusage ru{};
  if (getrusage(RUSAGE_THREAD, &ru) != 0) return 0;
  return static_cast<std::uint64_t>(ru.ru_nivcsw);
}

std::uint64_t PosixClock::now_ns() const { return read_clock(CLOCK_MONOTONIC); }

bool PosixClock::sleep_until_ns(std::uint64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / 1'000'000'000ULL);
  ts.tv_nsec = static_cast<long>(deadline_ns % 1'000'000'000ULL);
  int rc = 0;
  while ((rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr)) == EINTR) {
  }
  return rc == 0;
}

void LockstepClock::advance_to(std::uint64_t ns) {
  {
    std::lock_guard lock(mutex_);
    if (ns > now_) now_ = ns;
  }
  advanced_.notify_all();
}

void LockstepClock::shutdown() {
  {
    std::lock_guard lock(mutex_);
    shutdown_ = true;
  }
  advanced_.notify_all();
}

std::uint64_t LockstepClock::now_ns() const {
  std::lock_guard lock(mutex_);
  return now_;
}

bool LockstepClock::sleep_until_ns(std::uint64_t deadline_ns) {
  if (pump_) {
    while (now_ns() < deadline_ns) {
      if (!pump_()) return false;
    }
    return true;
  }
  std::unique_lock lock(mutex_);
  advanced_.wait(lock, [&] { return shutdown_ || now_ >= deadline_ns; });
  return now_ >= deadline_ns;
}

}  // namespace gw::hal

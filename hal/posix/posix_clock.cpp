#include "hal/posix/posix_clock.hpp"

#include <time.h>

#include <cerrno>

namespace gw::hal {
namespace {

std::uint64_t read_clock(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<std::uint64_t>(ts.tv_nsec);
}

// The calling thread's open CpuWindow.
struct ThreadWindow {
  bool open = false;
  CpuMark mark;
};
thread_local ThreadWindow t_window;

}  // namespace

std::uint64_t monotonic_raw_now_ns() { return read_clock(CLOCK_MONOTONIC_RAW); }
std::uint64_t thread_cpu_now_ns() { return read_clock(CLOCK_THREAD_CPUTIME_ID); }

std::uint64_t PosixClock::thread_cpu_time_ns() const {
  const std::uint64_t cpu = thread_cpu_now_ns();
  if (t_window.open) t_window.mark = CpuMark{monotonic_raw_now_ns(), cpu};
  return cpu;
}

CpuMark PosixClock::cpu_mark() const {
  if (t_window.open) return t_window.mark;
  return Clock::cpu_mark();
}

CpuWindow::CpuWindow() : was_open_(t_window.open), was_(t_window.mark) {
  const std::uint64_t cpu = thread_cpu_now_ns();
  t_window.mark = CpuMark{monotonic_raw_now_ns(), cpu};
  t_window.open = true;
}

CpuWindow::~CpuWindow() {
  t_window.open = was_open_;
  t_window.mark = was_;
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

std::uint64_t PosixClock::next_release_ns() {
  const std::uint64_t now = now_ns();
  if (!started_) {
    started_ = true;
    next_ = now + period_ns_;
  } else if (handed_out_) {
    handed_out_ = false;
    next_ += period_ns_;
    while (next_ + period_ns_ <= now) {
      next_ += period_ns_;
      ++skipped_;
    }
  }
  return next_;
}

Wake PosixClock::wait_release(Release& r, std::uint64_t timeout_us) {
  if (period_ns_ == 0) return Wake::none;
  const std::uint64_t release = next_release_ns();
  const std::uint64_t limit = now_ns() + timeout_us * 1000U;
  if (limit < release) {
    (void)sleep_until_ns(limit);
    return Wake::none;
  }
  if (!sleep_until_ns(release)) return Wake::none;
  handed_out_ = true;
  r = Release{released_++, release};
  return Wake::release;
}

bool PosixClock::idle_until_ns(std::uint64_t t_ns, std::uint64_t margin_ns) {
  if (period_ns_ == 0 || t_ns + margin_ns >= next_release_ns()) return false;
  return sleep_until_ns(t_ns);
}

}  // namespace gw::hal

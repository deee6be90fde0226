#include "wake_floor.hpp"

#include <linux/futex.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <cstdint>
#include <new>

namespace {

long futex(std::atomic<std::uint32_t>* w, int op, std::uint32_t v) {
  return syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(w), op, v, nullptr, nullptr, 0);
}

struct alignas(64) Word {
  std::atomic<std::uint32_t> v{0};
};

// Shared by the parent and the children (MAP_SHARED | MAP_ANONYMOUS, inherited by fork).
struct Shared {
  Word bell;                  // broadcast: the tick number
  Word done;                  // children done with the current tick
  Word parent;                // bumped by the last child; the parent sleeps on it
  Word go[256];               // per process: the tick number
};

double cpu_s(const rusage& r) {
  return static_cast<double>(r.ru_utime.tv_sec + r.ru_stime.tv_sec) +
         static_cast<double>(r.ru_utime.tv_usec + r.ru_stime.tv_usec) / 1e6;
}

}  // namespace

WakeFloor measure_wake_floor(int n, long ticks, bool broadcast) {
  WakeFloor f;
  if (n < 1 || n > 256 || ticks < 1) return f;
  void* mem = mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (mem == MAP_FAILED) return f;
  auto* sh = new (mem) Shared;
  rusage self0{};
  getrusage(RUSAGE_SELF, &self0);
  int started = 0;
  for (int k = 0; k < n; ++k, ++started) {
    const pid_t pid = fork();
    if (pid < 0) break;
    if (pid > 0) continue;
    std::atomic<std::uint32_t>& w = broadcast ? sh->bell.v : sh->go[k].v;
    for (long t = 1; t <= ticks; ++t) {
      for (std::uint32_t seen = w.load(); seen < static_cast<std::uint32_t>(t); seen = w.load())
        futex(&w, FUTEX_WAIT, seen);
      if (sh->done.v.fetch_add(1) + 1 == static_cast<std::uint32_t>(n)) {
        sh->parent.v.fetch_add(1);
        futex(&sh->parent.v, FUTEX_WAKE, 1);
      }
    }
    _exit(0);
  }
  if (started == n) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long t = 1; t <= ticks; ++t) {
      sh->done.v.store(0);
      std::uint32_t seen = sh->parent.v.load();
      if (broadcast) {
        sh->bell.v.store(static_cast<std::uint32_t>(t));
        futex(&sh->bell.v, FUTEX_WAKE, INT_MAX);
      } else {
        for (int k = 0; k < n; ++k) {
          sh->go[k].v.store(static_cast<std::uint32_t>(t));
          futex(&sh->go[k].v, FUTEX_WAKE, 1);
        }
      }
      while (sh->done.v.load() < static_cast<std::uint32_t>(n)) {
        futex(&sh->parent.v, FUTEX_WAIT, seen);
        seen = sh->parent.v.load();
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    f.ok = true;
    f.wall_us_per_tick = wall / static_cast<double>(ticks) * 1e6;
  }
  double children = 0;
  for (int k = 0; k < started; ++k) {
    int st = 0;
    rusage ru{};
    if (wait4(-1, &st, 0, &ru) > 0) children += cpu_s(ru);
  }
  rusage self1{};
  getrusage(RUSAGE_SELF, &self1);
  f.cpu_us_per_tick = (children + cpu_s(self1) - cpu_s(self0)) / static_cast<double>(ticks) * 1e6;
  munmap(mem, sizeof(Shared));
  return f;
}

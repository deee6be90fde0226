// Best-effort real-time scheduling for the real-time clock mode (host and ECU processes).
// Under the default CFS policy a process that sleeps to its next release is woken up late
// whenever the 2 cores are busy with anything else (compilers, other runs): wake-ups of
// 10–25 ms were measured, i.e. whole missed periods. SCHED_FIFO (POSIX.1-2008
// sched_setscheduler) wakes it at once; the kernel's RT throttling (sched_rt_runtime_us,
// 95 %) keeps a runaway task from locking the machine. Without the privilege the process
// stays on SCHED_OTHER and says so. Header-only so the ECU main can use it without linking
// the host library. SCHED_RESET_ON_FORK: processes the caller starts do not inherit it.
#pragma once

#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace gw::sim {

// Host above the ECUs: the host's tick feeds every ECU.
inline constexpr int kHostRtPriority = 20;
inline constexpr int kEcuRtPriority = 10;

// priority 0 = leave the policy alone. Returns e.g. "SCHED_FIFO 10" or
// "SCHED_OTHER (SCHED_FIFO 10: Operation not permitted)".
inline std::string apply_rt_priority(int priority) {
  if (priority <= 0) return "SCHED_OTHER (not requested)";
  sched_param sp{};
  sp.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO | SCHED_RESET_ON_FORK, &sp) == 0)
    return "SCHED_FIFO " + std::to_string(priority);
  const int e = errno;
  return "SCHED_OTHER (SCHED_FIFO " + std::to_string(priority) + ": " + std::strerror(e) + ")";
}

// Back to the default policy (SCHED_OTHER), e.g. for the work after a real-time run.
inline void drop_rt_priority() {
  const sched_param sp{};
  (void)sched_setscheduler(0, SCHED_OTHER, &sp);
}

// Locks the pages mapped now (MCL_CURRENT: code, the static EcuNode, the stack so far) in
// RAM, as a real-time Linux process does after its initialisation, so that no page fault
// or page-out delays a release. Not MCL_FUTURE: under an RLIMIT_MEMLOCK it would make later
// host-side allocations fail; the firmware allocates nothing after init anyway.
// Returns "memory locked" or why not.
inline std::string lock_current_memory() {
  if (mlockall(MCL_CURRENT) == 0) return "memory locked";
  const int e = errno;
  return std::string("memory not locked (mlockall: ") + std::strerror(e) + ")";
}

}  // namespace gw::sim

// Runs the task table (task_table.hpp) release by release, and keeps its release bookkeeping
// and execution-time measurement: run_release() calls the entry points of the rows due, by
// priority; the DP slice policy below bounds the dp_slice task; every measurement point sits
// here, so the profiler reads one place.
//
// Clocks: execution time is CLOCK_MONOTONIC_RAW (Clock::monotonic_raw_ns) around
// each task body, never simulated time. Release jitter and deadlines are on the scheduler time
// base Clock::now_ns (CLOCK_MONOTONIC in real time): jitter = actual start − nominal release.
// Preemption: a release is "preempted" — its time includes time that was not this task's —
// when the thread lost more than kStolenTimeThresholdNs of host time over it, host time
// beyond the thread's CPU time (Clock::thread_cpu_time_ns): the OS ran another thread (a
// context switch stops the thread's CPU clock), or took the time for work it does not charge
// to the thread. It is counted from the checkpoint the clock gives at the span's start
// (Clock::cpu_mark: the clocks read just outside the span, or a platform's earlier one) to
// the span's end, where the CPU time is read only if the span is longer than the threshold.
// Preempted releases are kept out of the "clean" histogram, so the code's own worst case is
// told from the machine's.
// Time the kernel does charge to the thread without running its code (interrupts handled on
// its CPU time, a hypervisor holding the vCPU where the guest sees no steal time) cannot be
// told; greenwave-noise-probe measures how much of it a machine has (docs/profiling.md).
// No OS, no heap: a test injects a fake Clock.
#pragma once

#include <cstddef>
#include <cstdint>

#include "firmware/scheduler/exec_histogram.hpp"
#include "firmware/scheduler/task_table.hpp"
#include "hal/clock.hpp"
#include "hal/task_stacks.hpp"

namespace gw::fw {

struct TaskStats {
  std::uint32_t count = 0;           // completed executions (slices for dp_slice)
  std::uint64_t last_ns = 0;         // execution time of the last one
  std::uint64_t min_ns = 0;          // valid when count > 0
  std::uint64_t max_ns = 0;
  std::uint64_t total_ns = 0;        // for the mean; 2^64 ns ≈ 584 years, no overflow
  std::uint32_t overruns = 0;        // executions longer than the task's budget
  std::uint32_t overruns_preempted = 0;  // of those, preempted (overruns − this = the code's own)
  std::uint32_t preempted = 0;       // executions during which the thread lost CPU time (switched out)
  std::uint32_t deadline_misses = 0; // real time: finished after the next release
  // Why (deadline_misses = late_start + long_exec + input_late), so that a miss caused by
  // the platform is told from one caused by the task's own code:
  std::uint32_t late_start_misses = 0;  // ran within its budget: its start came too late
  std::uint32_t long_exec_misses = 0;   // ran longer than its budget (slow, or preempted)
  std::uint32_t input_late_misses = 0;  // its inputs were not there (input_deadline_miss)
  // Release jitter (real time only; releases counted in jitter_count).
  std::uint32_t jitter_count = 0;
  std::uint64_t jitter_last_ns = 0;
  std::uint64_t jitter_max_ns = 0;
  std::uint64_t jitter_total_ns = 0;

  ExecHistogram hist;        // every execution
  ExecHistogram hist_clean;  // executions not preempted

  std::uint64_t mean_ns() const { return count > 0 ? total_ns / count : 0; }
  std::uint32_t overruns_clean() const { return overruns - overruns_preempted; }
  std::uint64_t jitter_mean_ns() const { return jitter_count > 0 ? jitter_total_ns / jitter_count : 0; }
};

// Real time DP policy (may_run_slice): idle time kept free before each release for the
// wake-up of the next one (scheduling latency of the host OS), and a bound on slices per
// period (10 ms / 50 µs — more than fit at the fastest slice measured).
inline constexpr std::uint32_t kRealtimeReleaseGuardUs = 1'000;
inline constexpr std::uint32_t kRealtimeMaxSlicesPerPeriod = 200;

// Host time of a span minus the thread's CPU time over it beyond which the span is labelled
// preempted: well above the CPU clock's read cost (< 1 µs), well below the control budget.
inline constexpr std::uint64_t kStolenTimeThresholdNs = 5'000;

class Scheduler {
 public:
  // One measured execution; returned by begin(), closed by end().
  struct Span {
    TaskId id = TaskId::control;
    std::uint64_t start_raw_ns = 0;
    hal::CpuMark mark;                  // Clock::cpu_mark() before the start
  };

  // The policies below follow the clock: on a free-running clock (hal::Clock::free_running,
  // real time) releases have jitter and deadlines and the DP fills the idle time; on a
  // stepped one (lockstep) time stands still in a release, so there are neither, and the DP
  // runs a fixed number of slices (deterministic runs).
  void init(const hal::Clock& clock);

  // Base tick `tick` starts (call before its first begin()). Free-running clock: it was
  // nominally released at release_ns (scheduler time base); records the release jitter
  // (now_ns() − release_ns) of every task released at this tick and sets their deadlines to
  // the next release. Also rolls the task-load window every planning period.
  // deadlines = false (the planning phase before release: the vehicle is held, there is no
  // control deadline to protect) records jitter but arms no deadline; overruns still count.
  void on_release(std::uint64_t tick, std::uint64_t release_ns, bool deadlines = true);

  // Runs the rows of kTaskTable due at release r (task_table.hpp due()), highest priority
  // first (kTaskOrder): each row's entry point on `app`, on the task's own stack when stacks
  // is given (the platform measures its depth), else on the caller's.
  void run_release(TaskBodies& app, const TaskRelease& r, hal::TaskStacks* stacks) const;

  Span begin(TaskId id) const;
  // Closes the span: exec time, overrun against the budget, and in real time a deadline miss
  // if now_ns() is past the task's deadline. Returns the exec time [ns].
  std::uint64_t end(const Span& s);

  // DP slice policy: may one more slice start now? Stepped clock: at most max_slices per
  // tick, a fixed count so that runs are deterministic. Free-running: as many as fit — a slice starts
  // only if realtime_slice_reserve_ns() still ends before the next control release (the
  // control deadline is never put at risk), at most kRealtimeMaxSlicesPerPeriod.
  bool may_run_slice(int slices_done_this_tick) const;
  // Real time: the time one more slice needs before the next release: the slice WCET
  // estimate — the larger of the table budget and the recent worst slice (decaying max,
  // capped at half a period) — plus kRealtimeReleaseGuardUs.
  std::uint64_t realtime_slice_reserve_ns() const;
  // Real time: the next base release (scheduler time base), set by on_release.
  std::uint64_t next_release_ns() const { return next_release_ns_; }

  // Real time: the task's release found its inputs not yet updated (the host's tick is
  // overdue, EcuNode::note_run_sync): counted as a deadline miss of that task.
  void input_deadline_miss(TaskId id);

  const TaskStats& stats(TaskId id) const { return stats_[static_cast<std::size_t>(id)]; }
  // The clock runs on during a release (real time): see init().
  bool free_running() const { return free_running_; }
  // Sum of exec times in the current / last completed planning period (100 ms), for the
  // EcuStatus task load.
  std::uint64_t busy_ns_last_window() const { return busy_last_window_ns_; }
  // Task load of the last window in percent of its length.
  double load_percent() const;
  // Host-clock span from the first begin() to the last end() [ns], for the CPU load of each
  // task over the whole run (TaskStats::total_ns / this).
  std::uint64_t measured_span_ns() const { return last_end_raw_ns_ > first_begin_raw_ns_ ? last_end_raw_ns_ - first_begin_raw_ns_ : 0; }

 private:
  const hal::Clock* clock_ = nullptr;
  bool free_running_ = false;
  TaskStats stats_[kTaskCount] = {};
  std::uint64_t deadline_ns_[kTaskCount] = {};
  std::uint64_t next_release_ns_ = 0;
  std::uint64_t slice_worst_ns_ = 0;  // decaying max of dp_slice exec times (end())
  std::uint64_t busy_window_ns_ = 0;
  std::uint64_t busy_last_window_ns_ = 0;
  mutable std::uint64_t first_begin_raw_ns_ = 0;  // set by the first begin()
  std::uint64_t last_end_raw_ns_ = 0;
};

// Two ExecHistograms per task (1.7 kB each) and the counters.
inline constexpr std::size_t kSchedulerBudgetBytes = 12 * 1024;
static_assert(sizeof(Scheduler) <= kSchedulerBudgetBytes, "Scheduler over its RAM budget");

}  // namespace gw::fw

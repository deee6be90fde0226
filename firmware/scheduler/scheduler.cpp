#include "firmware/scheduler/scheduler.hpp"

namespace gw::fw {

namespace {
constexpr std::uint64_t kNsPerUs = 1000;
}

void Scheduler::init(const hal::Clock& clock) {
  clock_ = &clock;
  free_running_ = clock.free_running();
  for (auto& s : stats_) s = TaskStats{};
  for (auto& d : deadline_ns_) d = 0;
  next_release_ns_ = 0;
  slice_worst_ns_ = 0;
  busy_window_ns_ = 0;
  busy_last_window_ns_ = 0;
  first_begin_raw_ns_ = 0;
  last_end_raw_ns_ = 0;
}

void Scheduler::run_release(TaskBodies& app, const TaskRelease& r, hal::TaskStacks* stacks) const {
  struct Call {
    TaskBodies* app;
    TaskEntry entry;
    const TaskRelease* release;
  };
  for (const std::size_t i : kTaskOrder) {
    const TaskSpec& t = kTaskTable[i];
    if (!due(t, r)) continue;
    if (stacks == nullptr) {
      (app.*t.entry)(r);
      continue;
    }
    Call c{&app, t.entry, &r};
    stacks->run(i, [](void* p) {
      const Call* call = static_cast<const Call*>(p);
      (call->app->*call->entry)(*call->release);
    }, &c);
  }
}

void Scheduler::on_release(std::uint64_t tick, std::uint64_t release_ns, bool deadlines) {
  if (released_at(task_spec(TaskId::planning), tick)) {
    busy_last_window_ns_ = busy_window_ns_;
    busy_window_ns_ = 0;
  }
  if (!free_running_ || clock_ == nullptr) return;
  const std::uint64_t now = clock_->now_ns();
  const std::uint64_t jitter = now > release_ns ? now - release_ns : 0;
  next_release_ns_ = release_ns + kBasePeriodUs * kNsPerUs;
  for (std::size_t i = 0; i < kTaskCount; ++i) {
    const TaskSpec& t = kTaskTable[i];
    if (!released_at(t, tick)) continue;
    TaskStats& s = stats_[i];
    ++s.jitter_count;
    s.jitter_last_ns = jitter;
    if (jitter > s.jitter_max_ns) s.jitter_max_ns = jitter;
    s.jitter_total_ns += jitter;
    deadline_ns_[i] = deadlines ? release_ns + t.period_us * kNsPerUs : 0;
  }
}

Scheduler::Span Scheduler::begin(TaskId id) const {
  if (clock_ == nullptr) return Span{id, 0, {}};
  // The checkpoint first, the start time last: its read is outside the span.
  const hal::CpuMark mark = clock_->cpu_mark();
  const std::uint64_t t0 = clock_->monotonic_raw_ns();
  if (first_begin_raw_ns_ == 0) first_begin_raw_ns_ = t0;
  return Span{id, t0, mark};
}

std::uint64_t Scheduler::end(const Span& sp) {
  if (clock_ == nullptr) return 0;
  const std::uint64_t now_raw = clock_->monotonic_raw_ns();
  const std::uint64_t exec = now_raw > sp.start_raw_ns ? now_raw - sp.start_raw_ns : 0;
  // Lost time needs the CPU time only when the span is longer than the threshold: a span
  // within it cannot have lost more than its own length. The read is a system call on a
  // POSIX host (CLOCK_THREAD_CPUTIME_ID has no vDSO path), so it is left out when it cannot
  // change the label.
  bool preempted = false;
  if (exec > kStolenTimeThresholdNs) {
    const std::uint64_t cpu_end = clock_->thread_cpu_time_ns();
    const std::uint64_t host = now_raw > sp.mark.raw_ns ? now_raw - sp.mark.raw_ns : 0;
    const std::uint64_t cpu = cpu_end > sp.mark.cpu_ns ? cpu_end - sp.mark.cpu_ns : 0;
    preempted = host > cpu + kStolenTimeThresholdNs;
  }
  last_end_raw_ns_ = now_raw;
  const auto i = static_cast<std::size_t>(sp.id);
  TaskStats& s = stats_[i];
  s.hist.add(exec);
  if (preempted) {
    if (s.preempted < UINT32_MAX) ++s.preempted;
  } else {
    s.hist_clean.add(exec);
  }
  if (s.count == 0 || exec < s.min_ns) s.min_ns = exec;
  if (exec > s.max_ns) s.max_ns = exec;
  s.last_ns = exec;
  s.total_ns += exec;
  if (s.count < UINT32_MAX) ++s.count;
  const bool over_budget = exec > task_spec(sp.id).budget_us * kNsPerUs;
  if (over_budget && s.overruns < UINT32_MAX) {
    ++s.overruns;
    if (preempted) ++s.overruns_preempted;
  }
  if (free_running_ && deadline_ns_[i] != 0 && clock_->now_ns() > deadline_ns_[i] &&
      s.deadline_misses < UINT32_MAX) {
    ++s.deadline_misses;
    if (over_budget) {
      ++s.long_exec_misses;
    } else {
      ++s.late_start_misses;
    }
  }
  if (sp.id == TaskId::dp_slice) {
    // Recent worst slice: jumps to a longer one, decays by 1/16 per slice (half-life ≈ 11).
    const std::uint64_t decayed = slice_worst_ns_ - slice_worst_ns_ / 16;
    slice_worst_ns_ = exec > decayed ? exec : decayed;
  }
  busy_window_ns_ += exec;
  return exec;
}

void Scheduler::input_deadline_miss(TaskId id) {
  TaskStats& s = stats_[static_cast<std::size_t>(id)];
  if (free_running_ && s.deadline_misses < UINT32_MAX) {
    ++s.deadline_misses;
    ++s.input_late_misses;
  }
}

bool Scheduler::may_run_slice(int slices_done_this_tick) const {
  const TaskSpec& t = task_spec(TaskId::dp_slice);
  if (!free_running_ || clock_ == nullptr) return slices_done_this_tick < static_cast<int>(t.max_slices);
  // Real time: the DP takes the period's idle time — slices back to back while the worst
  // slice seen so far (at least the table budget) plus a guard for the wake-up of the next
  // release still ends before that release. The control task is released on time, so its
  // deadline is never put at risk by the DP. The slice count is bounded only as a safety net.
  if (slices_done_this_tick >= static_cast<int>(kRealtimeMaxSlicesPerPeriod)) return false;
  return clock_->now_ns() + realtime_slice_reserve_ns() <= next_release_ns_;
}

std::uint64_t Scheduler::realtime_slice_reserve_ns() const {
  const std::uint64_t budget = task_spec(TaskId::dp_slice).budget_us * kNsPerUs;
  // A single pathological slice (the follower's role decision is one call of several ms)
  // must not starve the DP for good: the recent worst is capped at half a period and decays.
  const std::uint64_t cap = kBasePeriodUs * kNsPerUs / 2;
  const std::uint64_t worst = slice_worst_ns_ < cap ? slice_worst_ns_ : cap;
  return (worst > budget ? worst : budget) + kRealtimeReleaseGuardUs * kNsPerUs;
}

double Scheduler::load_percent() const {
  const double window_ns = static_cast<double>(task_spec(TaskId::planning).period_us) * 1e3;
  return static_cast<double>(busy_last_window_ns_) / window_ns * 100.0;
}

}  // namespace gw::fw

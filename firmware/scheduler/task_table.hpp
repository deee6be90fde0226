// The ECU's task table: tasks are data, as ArduPilot's SCHED_TASK rows — entry point, period,
// budget, priority, stack — and the scheduler runs them from it (Scheduler::run_release: the rows due at a
// release, highest priority first); the profiler reports against this same table. One row
// per TaskId, in TaskId order.
//
//   control   10 ms   CAN RX → E2E check → CACC / DP-reference tracking → SpeedCommand TX, and
//                     V2vBeaconTx every EcuNodeOptions::beacon_every_ticks releases
//   planning 100 ms   SPaT check (a confirmed change makes a leader re-plan), EcuStatus TX,
//                     EcuDiag once a second; at every release of the planning phase (Hold)
//   dp_slice  10 ms   in the time left after control (and planning): role decision and DP
//                     (EcuApp::plan_step), at most max_slices slices of work_units DP units
//                     each (firmware/planner/dp_planner.hpp: a unit is one DP stage /
//                     transition row / back-track stage / 256 cost points)
//
// Budgets are WCET allowances on the host clock (CLOCK_MONOTONIC_RAW); exceeding one is an
// overrun. A deadline is the task's next release (deadline = period); finishing later is a
// deadline miss (on a free-running clock only: in lockstep the host waits, so there are no
// deadlines).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/planner/planner_config.hpp"
#include "firmware_config/dp_slicing.hpp"

namespace gw::fw {

enum class TaskId : std::uint8_t { control = 0, planning = 1, dp_slice = 2 };
inline constexpr std::size_t kTaskCount = 3;

// What a task body is told about its release.
struct TaskRelease {
  std::uint64_t index = 0;  // release number (hal::Release::index): which tasks are due
  bool run = false;         // Run release (simulated time advances) or Hold (planning phase)
  double now_s = 0.0;       // simulated time of the release
};

// The task bodies the table's rows name (implemented by the ECU node).
class TaskBodies {
 public:
  virtual ~TaskBodies() = default;
  virtual void control_task(const TaskRelease& r) = 0;
  virtual void planning_task(const TaskRelease& r) = 0;
  virtual void dp_slices(const TaskRelease& r) = 0;
};
using TaskEntry = void (TaskBodies::*)(const TaskRelease&);

struct TaskSpec {
  TaskId id;
  const char* name;
  TaskEntry entry;             // the task's body
  std::uint32_t period_us;     // release period; a multiple of the base (control) period
  std::uint32_t budget_us;     // WCET budget per release (per slice for dp_slice)
  std::uint8_t priority;       // higher runs first within a release
  std::uint32_t stack_bytes;   // stack budget (the profiler checks the high-water mark against it)
  bool every_hold_release;     // released at every Hold release too, whatever the period
  std::uint16_t work_units;    // dp_slice: DP work units per slice; 0 for the others
  std::uint16_t max_slices;    // dp_slice: slices per release at most (lockstep); 0 for the others
};

inline constexpr std::uint32_t kBasePeriodUs = 10'000;  // docs/architecture.md: control period 10 ms

inline constexpr TaskSpec kControlTask{.id = TaskId::control, .name = "control", .entry = &TaskBodies::control_task,
                                       .period_us = kBasePeriodUs, .budget_us = 2'000, .priority = 3,
                                       .stack_bytes = 8 * 1024, .every_hold_release = false,
                                       .work_units = 0, .max_slices = 0};
inline constexpr TaskSpec kPlanningTask{.id = TaskId::planning, .name = "planning", .entry = &TaskBodies::planning_task,
                                        .period_us = 10 * kBasePeriodUs, .budget_us = 3'000, .priority = 2,
                                        .stack_bytes = 16 * 1024, .every_hold_release = true,
                                        .work_units = 0, .max_slices = 0};
// The DP's slicing is the platform's, set by the build (GREENWAVE_DP_UNITS_PER_SLICE and
// GREENWAVE_DP_SLICES_PER_PERIOD in CMake): a slice must fit its 600 µs budget on the core the
// image runs on. The host: 5 slices × 20 units = kPlannerUnitsPerSlice DP units per 10 ms, the
// planner's measured figure (firmware/planner/README.md "Slices"). The Cortex-M7 image (the
// cortex-m7 preset): 8 slices × 4 units, measured on the target ISA (docs/target.md "Slices").
// Either way the plan is the same; only how many periods it takes differs.
inline constexpr std::uint16_t kDpUnitsPerSlice = platform::kDpUnitsPerSlice;
inline constexpr std::uint16_t kDpSlicesPerPeriod = platform::kDpSlicesPerPeriod;
inline constexpr TaskSpec kDpSliceTask{.id = TaskId::dp_slice, .name = "dp_slice", .entry = &TaskBodies::dp_slices,
                                       .period_us = kBasePeriodUs, .budget_us = 600, .priority = 1,
                                       .stack_bytes = 16 * 1024, .every_hold_release = true,
                                       .work_units = kDpUnitsPerSlice, .max_slices = kDpSlicesPerPeriod};

inline constexpr std::array<TaskSpec, kTaskCount> kTaskTable = {kControlTask, kPlanningTask, kDpSliceTask};

constexpr const TaskSpec& task_spec(TaskId id) { return kTaskTable[static_cast<std::size_t>(id)]; }
constexpr const char* to_string(TaskId id) { return task_spec(id).name; }

// Periods in base ticks; a task is released at tick n when n is a multiple of it.
constexpr std::uint64_t period_ticks(const TaskSpec& t) { return t.period_us / kBasePeriodUs; }
constexpr bool released_at(const TaskSpec& t, std::uint64_t tick) { return tick % period_ticks(t) == 0; }
// Due at this release: a Run release at a multiple of its period, a Hold release if it says so.
constexpr bool due(const TaskSpec& t, const TaskRelease& r) { return r.run ? released_at(t, r.index) : t.every_hold_release; }

// Table indices by priority, highest first: the order the scheduler runs a release's tasks.
constexpr std::array<std::size_t, kTaskCount> priority_order() {
  std::array<std::size_t, kTaskCount> o{};
  for (std::size_t i = 0; i < kTaskCount; ++i) o[i] = i;
  for (std::size_t i = 1; i < kTaskCount; ++i) {  // insertion sort, descending priority
    for (std::size_t j = i; j > 0 && kTaskTable[o[j]].priority > kTaskTable[o[j - 1]].priority; --j) {
      const std::size_t t = o[j];
      o[j] = o[j - 1];
      o[j - 1] = t;
    }
  }
  return o;
}
inline constexpr std::array<std::size_t, kTaskCount> kTaskOrder = priority_order();

// The table is consistent: ids in order, entry points set, periods multiples of the base
// period, priorities distinct, the worst case of one base period within it.
constexpr bool task_table_ok() {
  std::uint64_t worst_us = 0;
  for (std::size_t i = 0; i < kTaskCount; ++i) {
    const TaskSpec& t = kTaskTable[i];
    if (static_cast<std::size_t>(t.id) != i || t.entry == nullptr) return false;
    if (t.period_us == 0 || t.period_us % kBasePeriodUs != 0) return false;
    for (std::size_t j = 0; j < i; ++j) {
      if (kTaskTable[j].priority == t.priority) return false;
    }
    worst_us += static_cast<std::uint64_t>(t.budget_us) * (t.max_slices > 0 ? t.max_slices : 1U);
  }
  return worst_us < kBasePeriodUs;
}
static_assert(task_table_ok(), "task table inconsistent or over-committed");
static_assert(kDpSliceTask.work_units * kDpSliceTask.max_slices <= kPlannerUnitsPerSlice,
              "DP work per period must be at most the planner's measured kPlannerUnitsPerSlice");

}  // namespace gw::fw

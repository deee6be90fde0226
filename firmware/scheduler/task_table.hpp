// The ECU's task table (STYLE 3): tasks are data — name, period, budget, priority, stack —
// and the profiler reports against this same table. One entry per TaskId, in TaskId order.
//
//   control   10 ms   CAN RX → E2E check → CACC / DP-reference tracking → SpeedCommand TX
//   planning 100 ms   conditions, roles, trajectory cache, V2V beacon and EcuStatus TX
//   dp_slice  every control period, in the time left after control (and planning): at most
//             max_slices slices of work_units DP units each (firmware/planner/dp_planner.hpp:
//             a unit is one DP stage / transition row / back-track / 256 cost points)
//
// Budgets are WCET allowances on the host clock (CLOCK_MONOTONIC_RAW); exceeding one is an
// overrun. A deadline is the task's next release (deadline = period); finishing later is a
// deadline miss (real-time mode only: in lockstep the host waits, so there are no deadlines).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/planner/planner_config.hpp"

namespace gw::fw {

enum class TaskId : std::uint8_t { control = 0, planning = 1, dp_slice = 2 };
inline constexpr std::size_t kTaskCount = 3;

struct TaskSpec {
  TaskId id;
  const char* name;
  std::uint32_t period_us;   // release period; a multiple of the base (control) period
  std::uint32_t budget_us;   // WCET budget per release (per slice for dp_slice)
  std::uint8_t priority;     // higher runs first within a tick (control > planning > dp_slice)
  std::uint32_t stack_bytes; // stack budget of the task (checked by the later profiling issue)
  std::uint16_t work_units;  // dp_slice: DP work units per slice; 0 for the others
  std::uint16_t max_slices;  // dp_slice: slices per period at most; 0 for the others
};

inline constexpr std::uint32_t kBasePeriodUs = 10'000;  // SPEC §2: control period 10 ms

inline constexpr std::array<TaskSpec, kTaskCount> kTaskTable = {{
    {TaskId::control, "control", kBasePeriodUs, 2'000, 3, 8 * 1024, 0, 0},
    {TaskId::planning, "planning", 10 * kBasePeriodUs, 3'000, 2, 16 * 1024, 0, 0},
    // 5 slices × 20 units = kPlannerUnitsPerSlice (100) DP units per 10 ms, the figure of
    // firmware/planner/README.md (a unit ≈ 4.5 µs mean in Release, the largest < 0.1 ms, so a
    // slice ≈ 90 µs mean). A paper-route solve (≈ 20 k units) takes ≈ 200 periods.
    {TaskId::dp_slice, "dp_slice", kBasePeriodUs, 600, 1, 16 * 1024, kPlannerUnitsPerSlice / 5, 5},
}};

constexpr const TaskSpec& task_spec(TaskId id) { return kTaskTable[static_cast<std::size_t>(id)]; }
constexpr const char* to_string(TaskId id) { return task_spec(id).name; }

// Periods in base ticks; a task is released at tick n when n is a multiple of it.
constexpr std::uint64_t period_ticks(const TaskSpec& t) { return t.period_us / kBasePeriodUs; }
constexpr bool released_at(const TaskSpec& t, std::uint64_t tick) { return tick % period_ticks(t) == 0; }

// The table is consistent: ids in order, periods multiples of the base period, priorities
// strictly ordered, the worst case of one base period within it.
constexpr bool task_table_ok() {
  std::uint64_t worst_us = 0;
  for (std::size_t i = 0; i < kTaskCount; ++i) {
    const TaskSpec& t = kTaskTable[i];
    if (static_cast<std::size_t>(t.id) != i) return false;
    if (t.period_us == 0 || t.period_us % kBasePeriodUs != 0) return false;
    if (i > 0 && t.priority >= kTaskTable[i - 1].priority) return false;
    worst_us += static_cast<std::uint64_t>(t.budget_us) * (t.max_slices > 0 ? t.max_slices : 1U);
  }
  return worst_us < kBasePeriodUs;
}
static_assert(task_table_ok(), "task table inconsistent or over-committed");
static_assert(kTaskTable[2].work_units * kTaskTable[2].max_slices == kPlannerUnitsPerSlice,
              "DP work per period must be the planner's measured kPlannerUnitsPerSlice");

}  // namespace gw::fw

// The ECU process's task stacks (hal::TaskStacks): one statically allocated stack per task of
// the task table, entered with Boost.Context's fcontext (make_fcontext per release,
// jump_fcontext in and out). A switch saves and restores only the callee-saved registers: no
// system call, unlike POSIX swapcontext, which saves and restores the signal mask with
// rt_sigprocmask on every switch (three system calls per task release). Each stack is painted
// with kPaint at init; high_water() scans from the far end for the first byte that is no
// longer the paint, so the figure is the deepest the task ever went (the classic RTOS method,
// e.g. FreeRTOS uxTaskGetStackHighWaterMark). The stacks are larger than the table's budgets
// (kPhysicalStackBytes), so a task over its budget is measured and reported, not crashed.
// Sanitizer builds tell ASan about each switch (__sanitizer_start_switch_fiber).
#pragma once

#include <boost/context/detail/fcontext.hpp>

#include <cstddef>
#include <cstdint>

#include "firmware/scheduler/task_table.hpp"
#include "hal/task_stacks.hpp"

namespace gw::sim {

inline constexpr std::size_t kPhysicalStackBytes = 256 * 1024;
inline constexpr std::uint8_t kPaint = 0xA5;

class FcontextTaskStacks final : public hal::TaskStacks {
 public:
  // stacks[k]: kPhysicalStackBytes of static storage for task k; painted here.
  explicit FcontextTaskStacks(std::uint8_t (*stacks)[kPhysicalStackBytes]);

  void run(std::size_t task, Body body, void* arg) override;

  // Deepest use of task k's stack so far [bytes] (painted bytes overwritten, from the top).
  std::size_t high_water(std::size_t task) const override;
  std::uint64_t runs(std::size_t task) const { return task < gw::fw::kTaskCount ? runs_[task] : 0; }

 private:
  static void entry(boost::context::detail::transfer_t from);

  std::uint8_t (*stacks_)[kPhysicalStackBytes];
  Body body_ = nullptr;
  void* arg_ = nullptr;
  const void* caller_stack_bottom_ = nullptr;
  std::size_t caller_stack_size_ = 0;
  std::uint64_t runs_[gw::fw::kTaskCount] = {};
};

}  // namespace gw::sim

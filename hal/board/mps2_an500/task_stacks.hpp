// Each task of the task table on its own stack, as an RTOS gives it one: the stacks are
// static, exactly the table's stack budgets (firmware/scheduler/task_table.hpp), painted at
// init; a task body runs in thread mode on the process stack (PSP) while interrupts stay on
// the main stack, and the high-water mark is the deepest byte no longer painted.
#pragma once

#include <cstddef>

#include "hal/task_stacks.hpp"

namespace gw::board {

class BoardTaskStacks final : public hal::TaskStacks {
 public:
  void paint();
  void run(std::size_t task, Body body, void* arg) override;
  std::size_t high_water(std::size_t task) const override;
  std::size_t size(std::size_t task) const;
};

}  // namespace gw::board

// Task stacks: runs a task body on that task's own stack, as an RTOS gives each task one.
// The firmware calls every task of the task table through this interface when the platform
// provides it (EcuNodeOptions::stacks), so the platform can measure each task's stack high-
// water mark against the table's stack budget (on a host: sim_host/ecu_main/task_stacks.hpp,
// ucontext stacks painted at init). Without one, the bodies run on the caller's stack.
#pragma once

#include <cstddef>

namespace gw::hal {

class TaskStacks {
 public:
  using Body = void (*)(void* arg);
  virtual ~TaskStacks() = default;
  // Runs body(arg) to completion on the stack of task `task` (the task table index) and
  // returns on the caller's stack.
  virtual void run(std::size_t task, Body body, void* arg) = 0;
  // Deepest use of task `task`'s stack so far [bytes]; 0 where the platform cannot tell.
  virtual std::size_t high_water(std::size_t task) const {
    (void)task;
    return 0;
  }
};

}  // namespace gw::hal

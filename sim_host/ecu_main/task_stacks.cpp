#include "sim_host/ecu_main/task_stacks.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#if defined(GW_TASK_STACKS_SANITIZED)
// compiler-rt sanitizer/common_interface_defs.h (GCC does not install the header).
extern "C" void __sanitizer_start_switch_fiber(void** fake_stack_save, const void* bottom, std::size_t size);
extern "C" void __sanitizer_finish_switch_fiber(void* fake_stack_save, const void** bottom_old, std::size_t* size_old);
#endif

namespace gw::sim {

namespace {
// makecontext passes only ints to the entry: the one running instance is kept here (one ECU
// per process, one thread runs its tasks).
UcontextTaskStacks* g_running = nullptr;
}  // namespace

UcontextTaskStacks::UcontextTaskStacks(std::uint8_t (*stacks)[kPhysicalStackBytes]) : stacks_(stacks) {
  for (std::size_t k = 0; k < gw::fw::kTaskCount; ++k) std::memset(stacks_[k], kPaint, kPhysicalStackBytes);
}

void UcontextTaskStacks::entry() {
  UcontextTaskStacks* self = g_running;
#if defined(GW_TASK_STACKS_SANITIZED)
  __sanitizer_finish_switch_fiber(nullptr, &self->caller_stack_bottom_, &self->caller_stack_size_);
#endif
  self->body_(self->arg_);
#if defined(GW_TASK_STACKS_SANITIZED)
  // This fiber ends here: no fake stack to keep.
  __sanitizer_start_switch_fiber(nullptr, self->caller_stack_bottom_, self->caller_stack_size_);
#endif
  // Returning resumes uc_link (the caller).
}

void UcontextTaskStacks::run(std::size_t task, Body body, void* arg) {
  if (task >= gw::fw::kTaskCount) std::abort();
  ++runs_[task];
  body_ = body;
  arg_ = arg;
  g_running = this;
  if (getcontext(&task_ctx_) != 0) std::abort();
  task_ctx_.uc_stack.ss_sp = stacks_[task];
  task_ctx_.uc_stack.ss_size = kPhysicalStackBytes;
  task_ctx_.uc_link = &caller_;
  makecontext(&task_ctx_, &UcontextTaskStacks::entry, 0);
#if defined(GW_TASK_STACKS_SANITIZED)
  void* fake = nullptr;
  __sanitizer_start_switch_fiber(&fake, stacks_[task], kPhysicalStackBytes);
#endif
  if (swapcontext(&caller_, &task_ctx_) != 0) std::abort();
#if defined(GW_TASK_STACKS_SANITIZED)
  __sanitizer_finish_switch_fiber(fake, nullptr, nullptr);
#endif
}

std::size_t UcontextTaskStacks::high_water(std::size_t task) const {
  if (task >= gw::fw::kTaskCount) return 0;
  // The stack grows down (x86-64, AArch64): the untouched paint is at the low addresses.
  // Word by word while the whole word is paint, then the bytes of the first touched word.
  const std::uint8_t* s = stacks_[task];
  std::uint64_t paint_word = 0;
  std::memset(&paint_word, kPaint, sizeof(paint_word));
  std::size_t k = 0;
  for (std::uint64_t w = 0; k + sizeof(w) <= kPhysicalStackBytes; k += sizeof(w)) {
    std::memcpy(&w, s + k, sizeof(w));
    if (w != paint_word) break;
  }
  while (k < kPhysicalStackBytes && s[k] == kPaint) ++k;
  return kPhysicalStackBytes - k;
}

}  // namespace gw::sim

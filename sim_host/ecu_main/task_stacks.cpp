#include "sim_host/ecu_main/task_stacks.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#if defined(GW_TASK_STACKS_SANITIZED)
// compiler-rt sanitizer/common_interface_defs.h (GCC does not install the header).
extern "C" void __sanitizer_start_switch_fiber(void** fake_stack_save, const void* bottom, std::size_t size);
extern "C" void __sanitizer_finish_switch_fiber(void* fake_stack_save, const void** bottom_old, std::size_t* size_old);
#endif

namespace gw::sim {

namespace ctx = boost::context::detail;

namespace {
// What high_water() compares the unused part of a stack with, a block at a time.
constexpr std::array<std::uint8_t, 4096> kPaintBlock = [] {
  std::array<std::uint8_t, 4096> b{};
  b.fill(kPaint);
  return b;
}();
static_assert(kPhysicalStackBytes % kPaintBlock.size() == 0);
}  // namespace

FcontextTaskStacks::FcontextTaskStacks(std::uint8_t (*stacks)[kPhysicalStackBytes]) : stacks_(stacks) {
  for (std::size_t k = 0; k < gw::fw::kTaskCount; ++k) std::memset(stacks_[k], kPaint, kPhysicalStackBytes);
}

// Runs on the task's stack: `from` is the caller's context, and its data the instance.
void FcontextTaskStacks::entry(ctx::transfer_t from) {
  auto* self = static_cast<FcontextTaskStacks*>(from.data);
#if defined(GW_TASK_STACKS_SANITIZED)
  __sanitizer_finish_switch_fiber(nullptr, &self->caller_stack_bottom_, &self->caller_stack_size_);
#endif
  self->body_(self->arg_);
#if defined(GW_TASK_STACKS_SANITIZED)
  // This fiber ends here: no fake stack to keep.
  __sanitizer_start_switch_fiber(nullptr, self->caller_stack_bottom_, self->caller_stack_size_);
#endif
  // Back to the caller for good: this context is never resumed (run() makes a fresh one).
  ctx::jump_fcontext(from.fctx, nullptr);
}

void FcontextTaskStacks::run(std::size_t task, Body body, void* arg) {
  if (task >= gw::fw::kTaskCount) std::abort();
  ++runs_[task];
  body_ = body;
  arg_ = arg;
  // make_fcontext takes the top of the stack (it grows down on x86-64 and AArch64).
  const ctx::fcontext_t task_ctx = ctx::make_fcontext(stacks_[task] + kPhysicalStackBytes, kPhysicalStackBytes,
                                                      &FcontextTaskStacks::entry);
#if defined(GW_TASK_STACKS_SANITIZED)
  void* fake = nullptr;
  __sanitizer_start_switch_fiber(&fake, stacks_[task], kPhysicalStackBytes);
#endif
  (void)ctx::jump_fcontext(task_ctx, this);
#if defined(GW_TASK_STACKS_SANITIZED)
  __sanitizer_finish_switch_fiber(fake, nullptr, nullptr);
#endif
}

std::size_t FcontextTaskStacks::high_water(std::size_t task) const {
  if (task >= gw::fw::kTaskCount) return 0;
  // The stack grows down (x86-64, AArch64): the untouched paint is at the low addresses.
  // Block by block (memcmp against a painted block: most of a stack is paint, and this runs
  // once a second per task) while the whole block is paint, then word by word, then the
  // bytes of the first touched word.
  const std::uint8_t* s = stacks_[task];
  std::size_t k = 0;
#if !defined(GW_TASK_STACKS_SANITIZED)
  // (Not under ASan: its memcmp checks the whole block, which may reach past the paint into
  // a frame's redzone; the word loop below stops at the first touched word.)
  while (k + kPaintBlock.size() <= kPhysicalStackBytes && std::memcmp(s + k, kPaintBlock.data(), kPaintBlock.size()) == 0)
    k += kPaintBlock.size();
#endif
  std::uint64_t paint_word = 0;
  std::memset(&paint_word, kPaint, sizeof(paint_word));
  for (std::uint64_t w = 0; k + sizeof(w) <= kPhysicalStackBytes; k += sizeof(w)) {
    std::memcpy(&w, s + k, sizeof(w));
    if (w != paint_word) break;
  }
  while (k < kPhysicalStackBytes && s[k] == kPaint) ++k;
  return kPhysicalStackBytes - k;
}

}  // namespace gw::sim

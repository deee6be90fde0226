#include "hal/board/mps2_an500/task_stacks.hpp"

#include <array>
#include <cstdint>
#include <cstring>

#include "firmware/scheduler/task_table.hpp"

extern "C" void gw_call_on_stack(gw::hal::TaskStacks::Body body, void* arg, void* stack_top);

namespace gw::board {

namespace {

constexpr std::uint8_t kPaint = 0xA5;

constexpr std::array<std::size_t, fw::kTaskCount + 1> offsets() {
  std::array<std::size_t, fw::kTaskCount + 1> o{};
  for (std::size_t k = 0; k < fw::kTaskCount; ++k) o[k + 1] = o[k] + ((fw::kTaskTable[k].stack_bytes + 7U) & ~std::size_t{7});
  return o;
}
constexpr auto kOffsets = offsets();

// All task stacks, in table order (each a multiple of 8 bytes, so every top is 8-aligned).
alignas(8) std::uint8_t g_stacks[kOffsets[fw::kTaskCount]];

}  // namespace

void BoardTaskStacks::paint() { std::memset(g_stacks, kPaint, sizeof g_stacks); }

std::size_t BoardTaskStacks::size(std::size_t task) const { return kOffsets[task + 1] - kOffsets[task]; }

void BoardTaskStacks::run(std::size_t task, Body body, void* arg) {
  if (task >= fw::kTaskCount) {
    body(arg);
    return;
  }
  gw_call_on_stack(body, arg, g_stacks + kOffsets[task + 1]);
}

std::size_t BoardTaskStacks::high_water(std::size_t task) const {
  if (task >= fw::kTaskCount) return 0;
  const std::uint8_t* base = g_stacks + kOffsets[task];
  const std::size_t n = size(task);
  std::size_t untouched = 0;
  while (untouched < n && base[untouched] == kPaint) ++untouched;
  return n - untouched;
}

}  // namespace gw::board

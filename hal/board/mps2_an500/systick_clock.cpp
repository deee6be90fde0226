#include "hal/board/mps2_an500/systick_clock.hpp"

#include "hal/board/mps2_an500/registers.hpp"

namespace gw::board {

namespace {
volatile std::uint32_t g_wraps = 0;       // SysTick reloads since start()
volatile std::uint64_t g_isr_cycles = 0;  // cycles spent in interrupt handlers (not SysTick's)
}  // namespace

extern "C" void gw_systick_handler() { g_wraps = g_wraps + 1U; }

void SysTickClock::start() {
  reg(kSystCsr) = 0;
  reg(kSystRvr) = kSystMax;
  reg(kSystCvr) = 0;
  // SysTick above every interrupt (priority 0; the UART's are lower), so a wrap is counted
  // even while a handler reads the clock.
  reg(kScbShpr3) = reg(kScbShpr3) & 0x00FFFFFFU;
  reg(kSystCsr) = kSystEnable | kSystTickInt | kSystClkSourceCpu;
}

std::uint64_t SysTickClock::cycles() {
  // The wrap count read on both sides of the counter: a reload in between is seen (its
  // handler runs at once, at the highest priority) and the read is repeated.
  for (;;) {
    const std::uint32_t hi = g_wraps;
    const std::uint32_t lo = reg(kSystCvr);
    if (hi == g_wraps) return (static_cast<std::uint64_t>(hi) * (kSystMax + 1U)) + (kSystMax - lo);
  }
}

std::uint64_t SysTickClock::cycles_to_ns(std::uint64_t c) {
  return c * 1'000'000'000ULL / kSysClkHz;  // 25 MHz: 40 ns per cycle, exact
}

bool SysTickClock::sleep_until_ns(std::uint64_t deadline_ns) {
  while (now_ns() < deadline_ns) wait_for_interrupt();  // SysTick wraps wake it at the latest
  return true;
}

std::uint64_t SysTickClock::thread_cpu_time_ns() const {
  for (;;) {
    const std::uint64_t isr = g_isr_cycles;
    const std::uint64_t c = cycles();
    if (isr == g_isr_cycles) return cycles_to_ns(c - isr);
  }
}

std::uint64_t isr_enter() { return SysTickClock::cycles(); }
void isr_leave(std::uint64_t entered) { g_isr_cycles = g_isr_cycles + (SysTickClock::cycles() - entered); }

}  // namespace gw::board

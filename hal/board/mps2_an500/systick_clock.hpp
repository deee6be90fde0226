// The board's hal::Clock: SysTick on the core clock, extended to 64 bits by counting its
// wraps in the SysTick handler. It is the measurement clock of the ECU image on the target
// (monotonic_raw_ns), and its "thread CPU time" is that time less the time spent in the
// board's interrupt handlers (isr_enter/isr_leave), so a task span that an interrupt
// stretched is labelled preempted, as on the host. Under QEMU with -icount shift=N each
// instruction advances the clock by 2^N ns, so these figures are instruction counts
// (docs/target.md "Timing").
#pragma once

#include <cstdint>

#include "hal/clock.hpp"

namespace gw::board {

class SysTickClock final : public hal::Clock {
 public:
  // Starts SysTick (core clock, interrupt on wrap) at the highest system-handler priority.
  void start();
  // Core-clock cycles since start().
  static std::uint64_t cycles();
  static std::uint64_t cycles_to_ns(std::uint64_t c);

  std::uint64_t now_ns() const override { return cycles_to_ns(cycles()); }
  bool sleep_until_ns(std::uint64_t deadline_ns) override;
  bool free_running() const override { return true; }
  std::uint64_t monotonic_raw_ns() const override { return now_ns(); }
  std::uint64_t thread_cpu_time_ns() const override;
};

// Interrupt handlers other than SysTick's bracket their work with these.
std::uint64_t isr_enter();
void isr_leave(std::uint64_t entered);

}  // namespace gw::board

#include "hal/board/mps2_an500/semihosting.hpp"

#include <cstdint>

namespace gw::board {

namespace {
constexpr std::uint32_t kSysExitExtended = 0x20U;             // SYS_EXIT_EXTENDED
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026U;  // ADP_Stopped_ApplicationExit
}  // namespace

void semihosting_exit(int code) {
  // Parameter block: reason, exit code (the spec's SYS_EXIT_EXTENDED, §5.6).
  volatile std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(code)};
  register std::uint32_t r0 __asm("r0") = kSysExitExtended;
  register volatile std::uint32_t* r1 __asm("r1") = block;
  __asm volatile("bkpt 0xAB" : : "r"(r0), "r"(r1) : "memory");
  for (;;) {
  }
}

}  // namespace gw::board

// Register addresses of the MPS2 AN500 board (Cortex-M7): the Armv7-M System Control Space
// (Armv7-M Architecture Reference Manual, B3.2 and B3.3) and the CMSDK APB UARTs (Arm
// Cortex-M System Design Kit Technical Reference Manual, ARM DDI 0479, §4.3; AN500 memory map:
// UART0 0x40004000, UART1 0x40005000, their RX interrupts IRQ 0 and 2).
#pragma once

#include <cstdint>

namespace gw::board {

inline volatile std::uint32_t& reg(std::uintptr_t addr) { return *reinterpret_cast<volatile std::uint32_t*>(addr); }

// SysTick (B3.3): control/status, reload, current value.
inline constexpr std::uintptr_t kSystCsr = 0xE000E010U;
inline constexpr std::uintptr_t kSystRvr = 0xE000E014U;
inline constexpr std::uintptr_t kSystCvr = 0xE000E018U;
inline constexpr std::uint32_t kSystEnable = 1U << 0;
inline constexpr std::uint32_t kSystTickInt = 1U << 1;
inline constexpr std::uint32_t kSystClkSourceCpu = 1U << 2;
inline constexpr std::uint32_t kSystMax = 0x00FFFFFFU;  // 24-bit down counter

// System control block: system handler priorities, fault status (B3.2).
inline constexpr std::uintptr_t kScbShpr3 = 0xE000ED20U;  // PendSV [23:16], SysTick [31:24]
inline constexpr std::uintptr_t kScbCfsr = 0xE000ED28U;
inline constexpr std::uintptr_t kScbHfsr = 0xE000ED2CU;
inline constexpr std::uintptr_t kScbMmfar = 0xE000ED34U;
inline constexpr std::uintptr_t kScbBfar = 0xE000ED38U;
// NVIC (B3.4): set-enable and priority registers.
inline constexpr std::uintptr_t kNvicIser0 = 0xE000E100U;
inline constexpr std::uintptr_t kNvicIpr0 = 0xE000E400U;

// CMSDK APB UART (DDI 0479 §4.3.2).
inline constexpr std::uintptr_t kUart0 = 0x40004000U;
inline constexpr std::uintptr_t kUart1 = 0x40005000U;
inline constexpr std::uintptr_t kUartData = 0x00U;
inline constexpr std::uintptr_t kUartState = 0x04U;
inline constexpr std::uintptr_t kUartCtrl = 0x08U;
inline constexpr std::uintptr_t kUartIntStatus = 0x0CU;  // read: status; write 1: clear
inline constexpr std::uintptr_t kUartBaudDiv = 0x10U;
inline constexpr std::uint32_t kUartStateTxFull = 1U << 0;
inline constexpr std::uint32_t kUartStateRxFull = 1U << 1;
inline constexpr std::uint32_t kUartStateRxOverrun = 1U << 3;
inline constexpr std::uint32_t kUartCtrlTxEn = 1U << 0;
inline constexpr std::uint32_t kUartCtrlRxEn = 1U << 1;
inline constexpr std::uint32_t kUartCtrlRxIntEn = 1U << 3;
inline constexpr std::uint32_t kUartIntRx = 1U << 1;
inline constexpr unsigned kUart0RxIrq = 0;

// The MPS2 FPGA's system clock, which clocks the core and SysTick (AN500: 25 MHz; QEMU's
// mps2 machines model the same SYSCLK).
inline constexpr std::uint32_t kSysClkHz = 25'000'000U;
// UART baud divider for 115200 baud at SYSCLK (DDI 0479: BAUDDIV = SYSCLK / baud, ≥ 16).
inline constexpr std::uint32_t kUartBaudDivider = kSysClkHz / 115'200U;

inline void wait_for_interrupt() { __asm volatile("wfi"); }
inline void irq_disable() { __asm volatile("cpsid i" ::: "memory"); }
inline void irq_enable() { __asm volatile("cpsie i" ::: "memory"); }
inline void data_sync() { __asm volatile("dsb 0xF" ::: "memory"); }

}  // namespace gw::board

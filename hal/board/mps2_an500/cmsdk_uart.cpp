#include "hal/board/mps2_an500/cmsdk_uart.hpp"

#include "hal/board/mps2_an500/registers.hpp"
#include "hal/board/mps2_an500/systick_clock.hpp"

namespace gw::board {

void CmsdkUart::start(bool rx_irq, unsigned irq) {
  reg(base_ + kUartBaudDiv) = kUartBaudDivider;
  reg(base_ + kUartCtrl) = kUartCtrlTxEn | kUartCtrlRxEn | (rx_irq ? kUartCtrlRxIntEn : 0U);
  if (rx_irq) {
    // Priority 0x80 (below SysTick's 0), then enabled (Armv7-M B3.4.7, B3.4.4).
    volatile auto* ipr = reinterpret_cast<volatile std::uint8_t*>(kNvicIpr0);
    ipr[irq] = 0x80U;
    reg(kNvicIser0 + 4U * (irq / 32U)) = 1U << (irq % 32U);
  }
}

void CmsdkUart::on_rx_interrupt() {
  const std::uint64_t t0 = isr_enter();
  const std::uint32_t state = reg(base_ + kUartState);
  if ((state & kUartStateRxOverrun) != 0U) {
    overruns_ = overruns_ + 1U;
    reg(base_ + kUartState) = kUartStateRxOverrun;  // write 1 to clear
  }
  while ((reg(base_ + kUartState) & kUartStateRxFull) != 0U) {
    const auto byte = static_cast<std::uint8_t>(reg(base_ + kUartData) & 0xFFU);
    const std::uint32_t next = (head_ + 1U) % kRxRing;
    if (next == tail_) {
      ring_drops_ = ring_drops_ + 1U;
    } else {
      ring_[head_] = byte;
      data_sync();
      head_ = next;
    }
  }
  reg(base_ + kUartIntStatus) = kUartIntRx;
  isr_leave(t0);
}

long CmsdkUart::read(std::uint8_t* buf, std::size_t n, std::uint64_t timeout_us) {
  if (overruns_ != 0U) return -1;
  const std::uint64_t deadline = SysTickClock::cycles() + timeout_us * (kSysClkHz / 1'000'000U);
  while (head_ == tail_) {
    if (timeout_us == 0 || SysTickClock::cycles() >= deadline) return 0;
    // Masked, so a byte that arrives between the check and the WFI still wakes it (WFI
    // wakes on a pending interrupt whatever PRIMASK says; Armv7-M B1.5.19).
    irq_disable();
    if (head_ == tail_) wait_for_interrupt();
    irq_enable();
  }
  std::size_t got = 0;
  while (got < n && tail_ != head_) {
    buf[got++] = ring_[tail_];
    tail_ = (tail_ + 1U) % kRxRing;
  }
  return static_cast<long>(got);
}

bool CmsdkUart::write(const std::uint8_t* buf, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    while ((reg(base_ + kUartState) & kUartStateTxFull) != 0U) {
    }
    reg(base_ + kUartData) = buf[i];
  }
  return true;
}

}  // namespace gw::board

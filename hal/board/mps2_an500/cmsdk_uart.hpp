// A CMSDK APB UART of the board as a hal::ByteStream (the SLCAN link, hal/slcan): received
// bytes are taken by the RX interrupt into a fixed ring, so nothing is lost while a task
// runs; a read waits for bytes with WFI (the core sleeps until the next interrupt); writes
// wait for the transmit register. The peer never "closes" a UART: read() returns -1 only
// after a receive overrun, the one loss the hardware reports (counted in overruns()).
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/byte_stream.hpp"

namespace gw::board {

class CmsdkUart final : public hal::ByteStream {
 public:
  // The receive ring: a tick's frames on one channel are ≈ 20 SLCAN lines of ≤ 27 bytes, so
  // 4 KiB holds several ticks.
  static constexpr std::size_t kRxRing = 4096;

  // base: kUart0 (interrupt-driven receive) or another UART used for output only.
  explicit CmsdkUart(std::uintptr_t base) : base_(base) {}
  // Enables TX and RX at the board's baud divider; with rx_irq, the RX interrupt (NVIC).
  void start(bool rx_irq, unsigned irq);

  long read(std::uint8_t* buf, std::size_t n, std::uint64_t timeout_us) override;
  bool write(const std::uint8_t* buf, std::size_t n) override;

  // Called from the RX interrupt handler: moves the received byte into the ring.
  void on_rx_interrupt();
  std::uint32_t overruns() const { return overruns_; }
  std::uint32_t ring_full_drops() const { return ring_drops_; }

 private:
  std::uintptr_t base_;
  std::uint8_t ring_[kRxRing] = {};
  volatile std::uint32_t head_ = 0;  // written by the interrupt
  volatile std::uint32_t tail_ = 0;  // written by read()
  volatile std::uint32_t overruns_ = 0;
  volatile std::uint32_t ring_drops_ = 0;
};

}  // namespace gw::board

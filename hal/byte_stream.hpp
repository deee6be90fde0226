// A byte pipe under a serial-line protocol (a UART, a tty, a socket): what SLCAN runs on
// (hal/slcan). Firmware-visible, no OS header: the MCU's UART and the host's tty/socket both
// implement it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gw::hal {

class ByteStream {
 public:
  virtual ~ByteStream() = default;
  // Reads up to n bytes into buf, waiting up to timeout_us for the first one (0 = poll).
  // Returns the number read (0: nothing within the timeout), or -1 once the peer has
  // closed or the stream failed (then every later call returns -1 too).
  virtual long read(std::uint8_t* buf, std::size_t n, std::uint64_t timeout_us) = 0;
  // Writes all n bytes; false when the stream failed or the peer has closed.
  virtual bool write(const std::uint8_t* buf, std::size_t n) = 0;
};

}  // namespace gw::hal

// A byte pipe under a serial-line protocol (SLCAN, hal/slcan/): a UART on the target, a tty,
// a pty or a UNIX socket on the host (hal/slcan/posix_byte_stream.hpp). Firmware-visible:
// no OS header, no allocation.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gw::hal {

// A byte pipe under a serial-line protocol (a UART, a tty, a socket).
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

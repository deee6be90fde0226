// The host's ByteStream (hal/byte_stream.hpp) for slcan:PATH, by what PATH is:
//   a UNIX socket   connected (AF_UNIX, SOCK_STREAM): what QEMU's
//                   `-chardev socket,path=PATH,server=on` listens on for an emulated UART
//   a tty or pty    opened O_RDWR|O_NOCTTY, raw (cfmakeraw; CLOCAL, CREAD), at the line speed
//                   `baud` (default kDefaultBaud)
//   another character device   opened O_RDWR|O_NOCTTY as it is (no termios, no line speed)
// Anything else is refused. Reads wait in ppoll(); writes wait for room as long as the peer
// keeps reading, and fail once it has read nothing for write_stall_us (a pty or socket peer
// that stopped reading would otherwise block the writer for ever; a real UART never stalls).
// A peer that closes (EOF, EIO from a pty whose master went away, EPIPE, ECONNRESET) or any
// other error fails the stream for good; error() says why.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "hal/byte_stream.hpp"

namespace gw::hal {

class PosixByteStream final : public ByteStream {
 public:
  enum class Kind { unix_socket, tty, char_device };
  static constexpr std::uint32_t kDefaultBaud = 115200;
  static constexpr std::uint64_t kDefaultWriteStallUs = 10'000'000;

  // nullptr and `error` ("slcan: PATH: <what>", with the OS's reason) on failure. baud 0 = the
  // default on a tty; a baud for anything but a tty is refused (it would be ignored).
  static std::unique_ptr<PosixByteStream> open(const std::string& path, std::uint32_t baud, std::string& error,
                                               std::uint64_t write_stall_us = kDefaultWriteStallUs);
  ~PosixByteStream() override;
  PosixByteStream(const PosixByteStream&) = delete;
  PosixByteStream& operator=(const PosixByteStream&) = delete;

  long read(std::uint8_t* buf, std::size_t n, std::uint64_t timeout_us) override;
  bool write(const std::uint8_t* buf, std::size_t n) override;

  Kind kind() const { return kind_; }
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  // Why the stream failed ("" while it works). Kept in a fixed buffer: failing allocates nothing.
  const char* error() const { return error_; }

 private:
  PosixByteStream(int fd, Kind kind, std::string path, std::uint64_t write_stall_us);
  void fail(const char* what, int err);

  int fd_;
  Kind kind_;
  std::string path_;
  std::uint64_t write_stall_us_;
  char error_[256] = {};
};

// True when termios has a speed constant for this line speed (the baud rates the slcan: URI
// accepts, hal/factory/bus_uri.hpp kSerialBauds, all have one).
bool termios_has_baud(std::uint32_t baud);

}  // namespace gw::hal

// SLCAN, the serial-line CAN protocol of Lawicel AB's CAN232 and CANUSB adapters ("Lawicel
// protocol"), used by slcand / the Linux slcan driver, python-can's slcan interface and most
// USB-CAN dongles: frames and commands as ASCII lines. The grammar below is that of
// LAWICEL AB, "CAN232 Version 3 Manual" (2010), and "CANUSB Manual" (same command set),
// section "ASCII Command Set":
//
//   tiiiL<dd×L>\r       standard (11-bit) data frame: iii = 3 hex digits ≤ 7FF, L = DLC 0..8,
//                       then L bytes as 2·L hex digits
//   TiiiiiiiiL<dd×L>\r  extended (29-bit) data frame: 8 hex digits ≤ 1FFFFFFF
//   riiiL\r             standard remote frame (L = the requested DLC, no data)
//   RiiiiiiiiL\r        extended remote frame
//   O\r                 open the CAN channel (only while closed)
//   C\r                 close the CAN channel
//   Sn\r                CAN bit rate n = 0..8 (kBitrates; only while closed)
//   V\r  N\r  F\r       version (reply Vhhss\r), serial number (Nxxxx\r), status flags (Fxx\r)
// Replies: \r = ok, BEL (0x07) = error; a device acknowledges a transmitted frame with z\r
// (standard) or Z\r (extended). Every other Lawicel command (s L P A X W M m U Z Q) is
// "invalid" here (a device answers BEL). Hex digits are read in either case, written upper case.
//
// This file has the formatting of lines and an incremental parser (bytes in, classified lines
// out) with counted, named errors; the channel logic (who answers what) is slcan_port.hpp.
// Firmware rules: no heap, no exceptions, no OS header.
#pragma once

#include <cstddef>
#include <cstdint>

#include "hal/can_frame.hpp"

namespace gw::hal::slcan {

inline constexpr std::uint8_t kCr = 0x0D;   // line terminator, and the "ok" reply
inline constexpr std::uint8_t kBel = 0x07;  // the "error" reply (ends a line by itself)

// The longest legal line without its terminator: 'T', 8 ID digits, the DLC, 16 data digits.
inline constexpr std::size_t kMaxLineChars = 1 + 8 + 1 + 2 * CanFrame::kMaxClassicLen;
// Room for any line format_*() writes, terminator included.
inline constexpr std::size_t kMaxLineBytes = kMaxLineChars + 1;

// CAN bit rate of each Sn code, n = 0..8 (CAN232 manual, command "Sn"; note that S7 is
// 800 kbit/s there, while python-can and the Linux slcan driver call it 750 kbit/s).
inline constexpr std::uint32_t kBitrates[] = {10000, 20000, 50000, 100000, 125000, 250000, 500000, 800000, 1000000};
inline constexpr std::uint8_t kBitrateCodes = sizeof kBitrates / sizeof kBitrates[0];
inline constexpr std::uint8_t kDefaultBitrateCode = 6;  // 500 kbit/s, the platoon bus rate

// The n of "Sn" for a bit rate in bit/s, or -1 when no code has that rate.
constexpr int bitrate_code(std::uint32_t bit_per_s) {
  for (std::uint8_t n = 0; n < kBitrateCodes; ++n)
    if (kBitrates[n] == bit_per_s) return n;
  return -1;
}

// Status flag bits of the F reply (CAN232 manual, command "F").
inline constexpr std::uint8_t kFlagRxFifoFull = 0x01;
inline constexpr std::uint8_t kFlagTxFifoFull = 0x02;
inline constexpr std::uint8_t kFlagErrorWarning = 0x04;
inline constexpr std::uint8_t kFlagDataOverrun = 0x08;
inline constexpr std::uint8_t kFlagErrorPassive = 0x20;
inline constexpr std::uint8_t kFlagArbitrationLost = 0x40;
inline constexpr std::uint8_t kFlagBusError = 0x80;

enum class LineKind : std::uint8_t {
  frame,    // t T r R
  command,  // O C Sn V N F (what an initiator sends)
  reply,    // \r BEL z Z Vhhss Nxxxx Fxx (what a device answers)
  bad,      // refused: `error` says why
};

enum class Command : std::uint8_t { open, close, bitrate, version, serial_number, status_flags };

enum class Reply : std::uint8_t {
  ok,             // \r (an empty line: also what a host sends to flush a half-typed command)
  error,          // BEL
  sent_standard,  // z\r: a t or r frame was transmitted
  sent_extended,  // Z\r: a T or R frame was transmitted
  version,        // Vhhss\r
  serial_number,  // Nxxxx\r
  status_flags,   // Fxx\r
};

enum class LineError : std::uint8_t {
  none,
  garbage,          // unknown first character, a non-hex digit where hex belongs, a control byte
  truncated,        // a frame line shorter than its DLC says (a valid line's prefix), or cut by a BEL
  overlong,         // longer than kMaxLineChars, or a frame line with more data than its DLC
  dlc_too_large,    // a DLC digit 9..F
  id_out_of_range,  // standard ID > 7FF or extended ID > 1FFFFFFF
  invalid_command,  // a Lawicel command not implemented here, or a malformed argument (S9, Ox)
};

const char* to_string(LineError e);

struct Line {
  LineKind kind = LineKind::bad;
  LineError error = LineError::none;  // kind == bad
  CanFrame frame;                     // kind == frame
  Command command = Command::open;    // kind == command
  std::uint8_t bitrate_code = 0;      // Command::bitrate: the n of Sn
  Reply reply = Reply::ok;            // kind == reply
  char info[5] = {};                  // Reply::version "hhss", Reply::serial_number "xxxx" (NUL-terminated)
  std::uint8_t flags = 0;             // Reply::status_flags
};

// Classifies one complete line, its terminator excluded (`n` bytes at `s`).
Line parse_line(const std::uint8_t* s, std::size_t n);

// Counts of every line the parser has delivered, by kind and by error.
struct LineCounts {
  std::uint32_t lines = 0;  // every line (\r- or BEL-terminated), bad ones included
  std::uint32_t frames = 0;
  std::uint32_t commands = 0;
  std::uint32_t replies = 0;
  std::uint32_t garbage = 0;
  std::uint32_t truncated = 0;
  std::uint32_t overlong = 0;
  std::uint32_t dlc_too_large = 0;
  std::uint32_t id_out_of_range = 0;
  std::uint32_t invalid_commands = 0;
};

class LineSink {
 public:
  virtual ~LineSink() = default;
  virtual void on_line(const Line& line) = 0;
};

// Incremental parser: bytes in any chunking, one on_line() per line, in order. A line ends
// at \r or at BEL (the error reply is a line by itself; bytes before a BEL that no \r ended
// are delivered first as a truncated line). A \n at the start of a line is skipped (a
// terminator that appends line feeds after each \r). A line that grows past kMaxLineChars is
// discarded up to its terminator and delivered once as overlong.
class LineParser {
 public:
  void feed(const std::uint8_t* data, std::size_t n, LineSink& sink);
  // Drops a partial line (nothing is delivered for it).
  void reset();
  const LineCounts& counts() const { return counts_; }

 private:
  void deliver(const Line& line, LineSink& sink);

  std::uint8_t buf_[kMaxLineChars] = {};
  std::size_t len_ = 0;
  bool overlong_ = false;
  LineCounts counts_;
};

enum class EncodeError : std::uint8_t {
  none,
  fd_frame,       // CAN FD: SLCAN has no FD lines; refused, never truncated to 8 bytes
  invalid_frame,  // validate_frame() refuses it
};

EncodeError check_encodable(const CanFrame& f);
// Writes f's line with its \r into out (room for kMaxLineBytes); returns its length, or 0
// (nothing written) when check_encodable(f) != none.
std::size_t format_frame(const CanFrame& f, std::uint8_t* out);
// "O\r", "C\r", "Sn\r", "V\r", "N\r", "F\r" into out (room for 3); 0 for a bit rate code > 8.
std::size_t format_command(Command c, std::uint8_t bitrate_code, std::uint8_t* out);
// \r, BEL, "z\r" or "Z\r" into out (room for 2); 0 for the replies that carry a value.
std::size_t format_reply(Reply r, std::uint8_t* out);
// "Vhhss\r" (hw, sw as two decimal digits each, 0..99), into out (room for 6); 0 if > 99.
std::size_t format_version_reply(std::uint8_t hardware, std::uint8_t software, std::uint8_t* out);
// "Nxxxx\r" from 4 letters or digits, into out (room for 6); 0 if one is neither.
std::size_t format_serial_reply(const char* four, std::uint8_t* out);
// "Fxx\r", into out (room for 4).
std::size_t format_flags_reply(std::uint8_t flags, std::uint8_t* out);

}  // namespace gw::hal::slcan

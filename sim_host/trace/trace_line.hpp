// One line of a CAN trace in any of the candump text forms, parsed without allocation:
//   (1700000000.123456) gw01 123#DEADBEEF          candump -l / -L (the log file form)
//   (1700000000.123456) gw01 7FF##5DEAD            CAN FD: "##", flags nibble, data
//   (1700000000.123456) gw01 321#R / 321#R3        remote frame (optional DLC digit)
//   (1700000000.123456) gw01 20000080#00...        error frame (CAN_ERR_FLAG in the 8-digit ID)
//   (1700000000.123456)  gw01  123   [4]  DE AD BE EF     candump stdout with -ta
//    gw01  123   [4]  DE AD BE EF                  candump stdout without a timestamp
//    gw01  123   [0]  remote request               stdout remote frame
//    gw01  123  [12]  01 02 … (FD, when the data has more than 8 bytes)
// The formats are can-utils lib.c sprint_canframe()/sprint_long_canframe(), which
// parse_canframe() reads back; error frames are CAN_ERR_FLAG 0x20000000 (linux/can/error.h).
#pragma once

#include <cstdint>
#include <string_view>

#include "hal/can_frame.hpp"

namespace gw::sim::trace {

enum class LineKind : std::uint8_t {
  frame,    // a data or remote frame in `frame`
  error,    // an error frame: frame.id holds the error class bits (without CAN_ERR_FLAG)
  skip,     // blank line or '#' comment
  bad,      // malformed: `error` says what
};

struct TraceLine {
  bool has_timestamp = false;  // the stdout form may lack one
  std::uint64_t timestamp_us = 0;
  std::string_view iface;      // points into the parsed line
  hal::CanFrame frame;
};

inline constexpr std::uint32_t kCanErrFlag = 0x20000000U;  // linux/can.h CAN_ERR_FLAG

// Parses one line (without its '\n'; a trailing '\r' or blanks are allowed). On kBad,
// `error` points to a static message.
LineKind parse_trace_line(std::string_view line, TraceLine& out, const char*& error);

// Writes "(sec.usec) iface frame\n" into `buf` (at least kMaxCandumpLine bytes), returns
// the length. No allocation: the host's trace writer calls it once per frame.
inline constexpr std::size_t kMaxCandumpLine = 64 + 1 + 8 + 3 + 128 + 32;
std::size_t format_candump_line_to(char* buf, std::uint64_t timestamp_us, std::string_view iface,
                                   const hal::CanFrame& f);

}  // namespace gw::sim::trace

// The candump log line (docs/spec.md §4), as can-utils lib.c sprint_canframe() writes and
// parse_canframe() reads it:
//   (1700000000.123456) vcan0 123#DEADBEEF      classic, 3 hex digits standard / 8 extended
//   (1700000000.123456) vcan0 321#R  / 321#R3   remote frame (with DLC digit when len > 0)
//   (1700000000.123456) vcan0 7FF##5DEAD        CAN FD: "##", flags nibble (FDF 0x04 | BRS
//                                               0x01 | ESI 0x02), data
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "hal/can_frame.hpp"

namespace gw::sim::trace {

struct CandumpRecord {
  std::uint64_t timestamp_us = 0;  // since the Unix epoch, as candump -l prints it
  std::string iface;
  hal::CanFrame frame;
};

// "123#DEADBEEF" (no timestamp, no interface). The frame must pass hal::validate_frame.
std::string format_candump_frame(const hal::CanFrame& f);
// "(sec.usec) iface frame" without a newline.
std::string format_candump_line(std::uint64_t timestamp_us, std::string_view iface, const hal::CanFrame& f);

// Parses "123#DEADBEEF". On failure returns false and says what is wrong in `error`.
bool parse_candump_frame(std::string_view text, hal::CanFrame& f, std::string& error);
// Parses a whole line (trailing '\r' / spaces allowed).
bool parse_candump_line(std::string_view line, CandumpRecord& rec, std::string& error);

}  // namespace gw::sim::trace

// greenwave-trace record / replay: candump and canplayer for any greenwave bus URI
// (socketcan:, ubus:, inproc:), so the user-space bus is as inspectable as vcan.
#pragma once

#include <cstdint>
#include <string>

namespace gw::tools {

// Records frames from `uri` into a candump log (interface name = the URI's channel) until
// `max_frames` frames (0 = unlimited) or `seconds` (0 = unlimited) or SIGINT/SIGTERM.
// Exit 2 when the bus or the log cannot be opened.
int record_bus(const std::string& uri, const std::string& log_path, std::uint64_t max_frames, double seconds);

// Sends the frames of a candump log onto `uri`, keeping their relative timing unless
// `as_fast_as_possible`. Malformed lines are reported with their number and skipped (exit 1);
// a log or bus that cannot be opened is exit 2.
int replay_log(const std::string& log_path, const std::string& uri, bool as_fast_as_possible);

}  // namespace gw::tools

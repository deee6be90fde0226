// The names a decode/plot filter gives, checked against the DBC before any frame is read:
// a node, message or signal glob that names nothing in the DBC is a typo, and is refused with
// the closest DBC name (edit distance), not answered with "0 frame(s) decoded".
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "tools/trace/decode_command.hpp"

namespace gw::tools {

// Levenshtein distance, case-insensitive (insert, delete, substitute: 1 each).
std::size_t edit_distance(std::string_view a, std::string_view b);

// "" when every --node names a DBC transmitter, every --message glob matches a DBC message,
// every --signal glob matches a signal of the messages the other filters keep, and together
// they keep at least one message; otherwise the message naming the option, its value and the
// closest DBC name. --channel globs are not checked here (the channels are in the trace).
std::string check_filter_names(const FrameFilter& f);

}  // namespace gw::tools

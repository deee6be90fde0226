// greenwave-trace decode: the frames of a trace decoded with the project's DBC (the
// generated tables, the same checks as the firmware's codecs), filtered, as aligned text,
// CSV (one row per frame, one column per selected signal) or JSON lines.
#pragma once

#include <cstdint>
#include <cstdio>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace gw::tools {

enum class DecodeFormat { text, csv, jsonl };

struct FrameFilter {
  std::vector<std::string> channels;  // globs on the interface name; empty = all
  std::set<std::uint32_t> ids;        // empty = all
  std::vector<std::string> messages;  // globs on the DBC message name
  std::vector<std::string> signals;   // globs on the signal name (decode/plot only)
  std::vector<std::string> nodes;     // DBC transmitters (HOST, ECU), case-insensitive
  std::optional<double> from_s, to_s; // time window [from, to] on the trace's timestamps
};

struct DecodeOptions {
  FrameFilter filter;
  DecodeFormat format = DecodeFormat::text;
  bool show_unknown = true;  // print frames of IDs the DBC lacks (text/JSON), as raw data
};

// Returns 0 when every line parsed and every selected frame decoded, 1 when some line was
// skipped or some frame failed to decode (each counted on stderr), 2 on an I/O error.
int decode_trace(const std::vector<std::string>& paths, const DecodeOptions& opt, std::FILE* out = stdout);

// True when the channel/message/node/ID/time part of the filter lets the frame through;
// message_index is -1 for an unknown ID.
bool filter_matches_message(const FrameFilter& f, int message_index);
bool glob_any(const std::vector<std::string>& globs, const char* name);

}  // namespace gw::tools

// Vector ASC, the text log of CANalyzer/CANoe:
//   export --asc: the lines can-utils log2asc (2020.11, the Debian 12 package) writes for the
//     same candump log, byte for byte: its 3-line header ("date <ctime of the first
//     timestamp>", "base hex  timestamps absolute", "no internal events logged"), times
//     relative to the first line, channel numbers 1.. in the order given by --channels (or
//     of first appearance), classic lines "<ch> <id> Rx d <dlc> <bytes>", "r <dlc>" for
//     remote frames, "ErrorFrame", and CANFD lines for FD frames. Several logs are merged into
//     one timeline (tools/trace/merged_input.hpp), each channel keeps its number, and comment
//     lines "// CAN channel N: NAME" after the header name them (log2asc names none).
//   import: an ASC file (classic "d"/"r" lines, CANFD lines, ErrorFrame; headers, comments,
//     "Begin/End TriggerBlock" and events skipped) back into candump -l lines, channel N
//     named <prefix><N-1> as asc2log does, timestamps = --base + the ASC time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace gw::tools {

int export_asc(const std::vector<std::string>& logs, const std::string& out_path, const std::vector<std::string>& channels);
int import_asc(const std::string& asc, const std::string& out_path, const std::string& prefix, double base_s);

}  // namespace gw::tools

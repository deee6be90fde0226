// greenwave-trace decode: every frame of a candump log decoded with the project's DBC
// (the generated codecs, so the decoding is exactly the firmware's).
#pragma once

#include <iosfwd>

namespace gw::tools {

// Prints "<timestamp> <iface> <ID> <Message> Signal=value unit …" per frame; frames of IDs the
// DBC does not know, or that fail to unpack (wrong DLC, out of range), are printed with the
// reason and counted. Returns 0 when every line parsed and decoded, 1 otherwise.
int decode_trace(std::istream& in, std::ostream& out, std::ostream& err);

}  // namespace gw::tools

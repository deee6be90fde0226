// The target image's console report (hal/board/mps2_an500/console.hpp): lines of the form
// "<prefix> key value key value …", integers in decimal, doubles as the hex bits of their
// IEEE 754 binary64 form. Parsing only; running the image is qemu_run.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace gw::sim {

// The words after `prefix` on the first console line that starts with "<prefix> "; nullopt
// when there is no such line.
std::optional<std::vector<std::string>> console_words(const std::string& output, const std::string& prefix);

// That line's words read as key value pairs ("drops unknown_id 0 bad_format 0" with prefix
// "drops"); empty when there is no such line.
std::map<std::string, std::string> console_pairs(const std::string& output, const std::string& prefix);

// The word after `key` on that line ("" if none): console_field(out, "plan cost", "total")
// for "plan cost total 0x… energy_wh …".
std::string console_field(const std::string& output, const std::string& prefix, const std::string& key);

// A double printed as its bits ("0x" + 16 hex digits).
bool parse_double_bits(const std::string& text, double& out);

}  // namespace gw::sim

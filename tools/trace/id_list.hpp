// CAN ID lists on the command line: hexadecimal, with or without "0x", comma-separated
// ("200,0x1ABCDEF0"), the way stats prints them and candump's filters take them.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>

namespace gw::tools {

// nullopt and `error` naming the bad item on failure.
std::optional<std::set<std::uint32_t>> parse_id_list(const std::string& list, std::string& error);

}  // namespace gw::tools

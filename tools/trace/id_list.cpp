#include "tools/trace/id_list.hpp"

#include <sstream>

namespace gw::tools {

std::optional<std::set<std::uint32_t>> parse_id_list(const std::string& list, std::string& error) {
  std::set<std::uint32_t> ids;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::string h = item;
    if (h.size() > 2 && h[0] == '0' && (h[1] == 'x' || h[1] == 'X')) h = h.substr(2);
    bool ok = !h.empty() && h.size() <= 8;
    std::uint32_t v = 0;
    for (char c : h) {
      int d = -1;
      if (c >= '0' && c <= '9') d = c - '0';
      else if (c >= 'a' && c <= 'f') d = c - 'a' + 10;
      else if (c >= 'A' && c <= 'F') d = c - 'A' + 10;
      if (d < 0) ok = false;
      else v = (v << 4) | static_cast<std::uint32_t>(d);
    }
    if (!ok || v > 0x1FFFFFFFU) {
      error = "'" + item + "' is not a CAN ID (hexadecimal, 0..1FFFFFFF, with or without 0x)";
      return std::nullopt;
    }
    ids.insert(v);
  }
  if (ids.empty()) {
    error = "empty ID list";
    return std::nullopt;
  }
  return ids;
}

}  // namespace gw::tools

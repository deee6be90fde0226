#include "sim_host/target/console_lines.hpp"

#include <cstdint>
#include <cstring>
#include <sstream>

namespace gw::sim {

std::optional<std::vector<std::string>> console_words(const std::string& output, const std::string& prefix) {
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix + " ", 0) != 0) continue;
    std::istringstream words(line.substr(prefix.size()));
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    return w;
  }
  return std::nullopt;
}

std::map<std::string, std::string> console_pairs(const std::string& output, const std::string& prefix) {
  std::map<std::string, std::string> out;
  if (const auto w = console_words(output, prefix))
    for (std::size_t i = 0; i + 1 < w->size(); i += 2) out[(*w)[i]] = (*w)[i + 1];
  return out;
}

std::string console_field(const std::string& output, const std::string& prefix, const std::string& key) {
  if (const auto w = console_words(output, prefix))
    for (std::size_t i = 0; i + 1 < w->size(); ++i)
      if ((*w)[i] == key) return (*w)[i + 1];
  return "";
}

bool parse_double_bits(const std::string& text, double& out) {
  if (text.size() != 18 || text.rfind("0x", 0) != 0) return false;
  std::uint64_t u = 0;
  for (std::size_t i = 2; i < text.size(); ++i) {
    const char c = text[i];
    const int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
    if (d < 0) return false;
    u = (u << 4U) | static_cast<std::uint64_t>(d);
  }
  std::memcpy(&out, &u, sizeof out);
  return true;
}

}  // namespace gw::sim

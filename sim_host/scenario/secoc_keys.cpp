#include "sim_host/scenario/secoc_keys.hpp"

#include <cctype>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "sim_host/scenario/scenario_loader.hpp"

namespace gw::sim {

namespace {

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool valid_name(const std::string& n) {
  if (n == "spat") return true;
  return n.size() == 5 && n.compare(0, 3, "ecu") == 0 && std::isdigit(static_cast<unsigned char>(n[3])) &&
         std::isdigit(static_cast<unsigned char>(n[4])) && n != "ecu00";
}

}  // namespace

std::string secoc_ecu_key_name(int index0) { return fmt::format("ecu{:02}", index0 + 1); }

SecOcKeys parse_secoc_keys(const std::string& text, const std::string& source_name) {
  SecOcKeys out;
  out.path = source_name;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream ls(line);
    std::string name, hex, extra;
    if (!(ls >> name)) continue;
    auto fail = [&](const std::string& what) {
      throw ScenarioError(fmt::format("{}:{}: {}", source_name, lineno, what));
    };
    if (!valid_name(name)) fail(fmt::format("unknown key name '{}' (expected spat or ecu01..ecu99)", name));
    if (!(ls >> hex)) fail(fmt::format("key '{}' has no value (expected 32 hex digits)", name));
    if (ls >> extra) fail(fmt::format("key '{}': unexpected '{}' after the value", name, extra));
    if (hex.size() != 32) fail(fmt::format("key '{}': {} hex digits, expected 32 (AES-128)", name, hex.size()));
    gw::fw::secoc::Key k;
    for (std::size_t i = 0; i < 16; ++i) {
      const int hi = hex_digit(hex[2 * i]), lo = hex_digit(hex[2 * i + 1]);
      if (hi < 0 || lo < 0) fail(fmt::format("key '{}': '{}' is not a hex digit", name, hi < 0 ? hex[2 * i] : hex[2 * i + 1]));
      k.bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
    }
    if (!out.keys.emplace(name, k).second) fail(fmt::format("key '{}' is given twice", name));
  }
  return out;
}

gw::fw::secoc::Provision secoc_provision(const SecOcKeys& keys, bool enabled, int index0) {
  gw::fw::secoc::Provision p;
  if (!enabled) return p;
  p.enabled = true;
  p.spat = keys.keys.at("spat");
  p.own = keys.keys.at(secoc_ecu_key_name(index0));
  p.has_predecessor = index0 > 0;
  if (p.has_predecessor) p.predecessor = keys.keys.at(secoc_ecu_key_name(index0 - 1));
  return p;
}

SecOcKeys load_secoc_keys(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ScenarioError(fmt::format("{}: cannot read the SecOC key file", path));
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_secoc_keys(ss.str(), path);
}

}  // namespace gw::sim

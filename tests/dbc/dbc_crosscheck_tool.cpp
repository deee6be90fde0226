// Helper driven by canmatrix_crosscheck.py: exposes the generated codecs on stdin/stdout.
//   pack:   "ID v0 v1 ..." (hex ID, physical values in DBC signal order) -> "ID#HEX" or "ID !status"
//   unpack: "ID#HEX"                                                      -> "ID ok v0 v1 ..." or "ID !status"
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "can_dbc/greenwave_dbc.hpp"

namespace {

int run_pack() {
  std::string line;
  while (std::getline(std::cin, line)) {
    std::istringstream in(line);
    std::uint32_t id = 0;
    in >> std::hex >> id >> std::dec;
    std::vector<double> values;
    double v = 0;
    while (in >> v) {
      values.push_back(v);
    }
    std::uint8_t data[64] = {};
    const gw::dbc::Status s = gw::dbc::pack_physical(id, values.data(), values.size(), data);
    const int index = gw::dbc::find_message_index(id);
    std::printf("%03X", id);
    if (s != gw::dbc::Status::ok || index < 0) {
      std::printf(" !%s\n", gw::dbc::to_string(s));
      continue;
    }
    std::printf("#");
    for (int i = 0; i < gw::dbc::kMessages[index].dlc; ++i) {
      std::printf("%02X", data[i]);
    }
    std::printf("\n");
  }
  return 0;
}

int run_unpack() {
  std::string line;
  while (std::getline(std::cin, line)) {
    const auto hash = line.find('#');
    if (hash == std::string::npos) {
      continue;
    }
    const auto id = static_cast<std::uint32_t>(std::stoul(line.substr(0, hash), nullptr, 16));
    const std::string hex = line.substr(hash + 1);
    std::uint8_t data[64] = {};
    const auto len = static_cast<std::uint8_t>(hex.size() / 2);
    for (std::size_t i = 0; i < len && i < 64; ++i) {
      data[i] = static_cast<std::uint8_t>(std::stoul(hex.substr(2 * i, 2), nullptr, 16));
    }
    double values[64] = {};
    const gw::dbc::Status s = gw::dbc::unpack_physical(id, data, len, values, 64);
    std::printf("%03X", id);
    if (s != gw::dbc::Status::ok) {
      std::printf(" !%s\n", gw::dbc::to_string(s));
      continue;
    }
    std::printf(" ok");
    const int index = gw::dbc::find_message_index(id);
    for (std::size_t i = 0; i < gw::dbc::kMessages[index].signal_count; ++i) {
      std::printf(" %.17g", values[i]);
    }
    std::printf("\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "pack") {
    return run_pack();
  }
  if (mode == "unpack") {
    return run_unpack();
  }
  std::fprintf(stderr, "usage: %s pack|unpack < lines\n", argv[0]);
  return 2;
}

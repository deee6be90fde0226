// SecOC key files (docs/secoc.md "Keys"): one AES-128 key per line, `<name> <32 hex digits>`,
// `#` starts a comment. Names: `spat` (the traffic lights, i.e. the host) and `ecuNN` (vehicle
// NN, two digits, 1-based). Every error names file:line and throws ScenarioError.
#pragma once

#include <map>
#include <string>

#include "firmware/secoc/secoc_config.hpp"

namespace gw::sim {

struct SecOcKeys {
  std::string path;
  std::map<std::string, gw::fw::secoc::Key> keys;
};

SecOcKeys parse_secoc_keys(const std::string& text, const std::string& source_name);
SecOcKeys load_secoc_keys(const std::string& path);
// The key of vehicle `index0` (0-based) in the file's naming: "ecu01" for vehicle 1.
std::string secoc_ecu_key_name(int index0);
// What the image of vehicle index0 is provisioned with: its own key, its predecessor's, the
// lights'. Disabled when `enabled` is false. The keys must be there (the loader checked).
gw::fw::secoc::Provision secoc_provision(const SecOcKeys& keys, bool enabled, int index0);

}  // namespace gw::sim

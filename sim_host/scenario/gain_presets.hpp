// Named CACC gain presets selectable from a scenario file ([cacc] gains = "<name>").
#pragma once

#include <string>

#include "sim_host/scenario/scenario.hpp"

namespace gw::sim {

// nullptr when no preset has that name.
const CaccGains* find_gain_preset(const std::string& name);
// "\"paper\", \"tuned\"" for messages.
std::string gain_preset_names();

}  // namespace gw::sim

#include "sim_host/scenario/gain_presets.hpp"

#include <array>
#include <utility>

namespace gw::sim {

namespace {
// paper: K = [k_p k_d k_a] = [0.001 10 1], paper §3.2 ("for both scenarios examined").
// tuned: K = [0.6 1.5 0], designed with `greenwave stability` (firmware/control/cacc_params.hpp
//        kTunedGains): all poles real, slowest time constant 1.38 s instead of the paper
//        preset's ~10⁴ s gap correction, ‖Γ‖∞ = 1 for every V2V delay θ ≤ 0.15 s at h = 0.7 s.
const std::array<std::pair<const char*, CaccGains>, 2> kPresets{{
    {"paper", {0.001, 10.0, 1.0}},
    {"tuned", {0.6, 1.5, 0.0}},
}};
}  // namespace

const CaccGains* find_gain_preset(const std::string& name) {
  for (const auto& [n, g] : kPresets)
    if (name == n) return &g;
  return nullptr;
}

std::string gain_preset_names() {
  std::string out;
  for (const auto& [n, g] : kPresets) out += (out.empty() ? "\"" : ", \"") + std::string(n) + "\"";
  return out;
}

}  // namespace gw::sim

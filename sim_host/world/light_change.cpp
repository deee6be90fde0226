#include "sim_host/world/light_change.hpp"

#include <cmath>

namespace gw::sim {

gw::model::SignalTiming changed_timing(const gw::model::SignalTiming& before, const LightChange& c, std::size_t j) {
  if (!c.active() || !c.applies_to(j)) return before;
  gw::model::SignalTiming r = before;
  if (c.green_s > 0.0) r.green_s = c.green_s;
  if (c.red_s > 0.0) r.red_s = c.red_s;
  // The green start (offset, signal_timing.hpp) moves by shift_s, kept in [0, cycle).
  double off = std::fmod(before.offset_s + c.shift_s, r.cycle_s());
  if (off < 0.0) off += r.cycle_s();
  r.offset_s = off;
  return r;
}

bool changes_anything(const std::vector<gw::model::SignalTiming>& lights, const LightChange& c) {
  for (std::size_t j = 0; j < lights.size(); ++j) {
    const auto a = changed_timing(lights[j], c, j);
    const auto& b = lights[j];
    const double d = std::fmod(std::fabs(a.offset_s - std::fmod(b.offset_s, b.cycle_s())), a.cycle_s());
    if (a.green_s != b.green_s || a.red_s != b.red_s || (d > 1e-9 && a.cycle_s() - d > 1e-9)) return true;
  }
  return false;
}

}  // namespace gw::sim

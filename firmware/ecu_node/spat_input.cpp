#include "firmware/ecu_node/spat_input.hpp"

#include <cmath>

namespace gw::fw {

namespace {
double wrap(double x, double cycle) {
  if (!(cycle > 0.0)) return 0.0;
  double r = std::fmod(x, cycle);
  if (r < 0.0) r += cycle;
  return r;
}
}  // namespace

gw::model::SignalTiming timing_from_spat(const SpatSample& s, double now_s) {
  gw::model::SignalTiming t;
  t.position_m = s.stop_line_m;
  t.green_s = s.green_s;
  t.red_s = s.red_s;
  const double cycle = s.green_s + s.red_s;
  // Green: it started green − ttc ago. Red: the next green starts in ttc.
  const double green_start = s.green ? now_s - (s.green_s - s.time_to_change_s) : now_s + s.time_to_change_s;
  t.offset_s = wrap(green_start, cycle);
  return t;
}

bool same_signal_timing(const gw::model::SignalTiming& a, const gw::model::SignalTiming& b) {
  constexpr double kPosTol = 0.5 + 1e-6;
  constexpr double kDurTol = 0.05 + 1e-6;
  constexpr double kOffTol = 0.1 + 1e-6;
  if (std::fabs(a.position_m - b.position_m) > kPosTol) return false;
  if (std::fabs(a.green_s - b.green_s) > kDurTol || std::fabs(a.red_s - b.red_s) > kDurTol) return false;
  const double cycle = b.cycle_s();
  const double d = wrap(a.offset_s - b.offset_s, cycle);
  return d <= kOffTol || cycle - d <= kOffTol;
}

}  // namespace gw::fw

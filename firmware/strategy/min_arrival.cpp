#include "firmware/strategy/min_arrival.hpp"

namespace gw::fw {

double profile_arrival_time(const MotionProfile& p, double x_m) {
  if (p.point_count < 1) return 0.0;
  const double rel = (x_m - p.s0_m) / p.ds_m;
  if (rel <= 0.0) return p.t_s[0];
  const int last = p.point_count - 1;
  if (rel >= last) {
    const auto u = static_cast<unsigned>(last);
    const double v = p.v_mps[u] > 0.1 ? p.v_mps[u] : 0.1;
    return p.t_s[u] + (x_m - p.end_position()) / v;
  }
  const auto k = static_cast<unsigned>(rel);
  const double f = rel - k;
  return p.t_s[k] + f * (p.t_s[k + 1] - p.t_s[k]);
}

void fill_min_arrival_times(const MotionProfile& predecessor, double predecessor_length_m, double standstill_m,
                            double headway_s, double s0_m, double ds_m, int points, double* out) {
  for (int k = 0; k < points; ++k) {
    const double s = s0_m + ds_m * k;
    out[k] = profile_arrival_time(predecessor, s + predecessor_length_m + standstill_m) + headway_s;
  }
  // The start itself is where the vehicle waits at t0; no bound there.
  if (points > 0) out[0] = -1e300;
}

}  // namespace gw::fw

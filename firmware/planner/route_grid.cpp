#include "firmware/planner/route_grid.hpp"

#include <cmath>

namespace gw::fw {

namespace {
unsigned u(int i) { return static_cast<unsigned>(i); }
}  // namespace

int light_point_index(double position_m, double s0_m, double ds_m) {
  const double point = std::round((position_m - s0_m) / ds_m);
  return point >= -1e9 && point <= 1e9 ? static_cast<int>(point) : -1;
}

bool RouteGrid::build(const PlanningProblem& p, const double* t_min_copy, int t_min_count_in) {
  problem = &p;
  t_min = t_min_copy;
  t_min_count = t_min_count_in;
  light_count = 0;
  if (p.motor_map == nullptr) return false;
  if (!(p.ds_m > 0.0) || !(p.velocity_step_mps > 0.0)) return false;
  if (!(p.a_max_mps2 > 0.0) || !(p.a_min_mps2 < 0.0) || !(p.weights.v_des_mps > 0.0)) return false;
  if (!(p.v0_mps >= 0.0) || !std::isfinite(p.t0_s) || !(p.t_max_s > p.t0_s)) return false;
  if (p.zone_count < 0 || p.zone_count > kMaxSpeedZones) return false;
  const double span = (p.route_length_m - p.s0_m) / p.ds_m;
  if (!(span > 0.0) || span > kMaxSteps) return false;
  steps = static_cast<int>(std::ceil(span - 1e-9));
  if (steps < 1 || steps > kMaxSteps) return false;
  // Top grid speed: the highest limit on the route.
  double v_cap = p.speed_limit_mps;
  for (int z = 0; z < p.zone_count; ++z) v_cap = std::fmax(v_cap, p.zones[u(z)].limit_mps);
  dv = p.velocity_step_mps;
  const double top = std::floor(v_cap / dv + 1e-9);
  if (!(top >= 1.0) || top + 1.0 > kMaxVelocityPoints) return false;
  nv = static_cast<int>(top) + 1;
  v_top = (nv - 1) * dv;
  // One step may change speed by at most √(2·|a|·ds) (from standstill).
  const double a_abs = std::fmax(p.a_max_mps2, -p.a_min_mps2);
  if (std::sqrt(2.0 * a_abs * p.ds_m) / dv > kMaxSpeedOffset - 1e-9) return false;
  // Lights on the route, sorted by point (insertion sort; at most kMaxLights).
  for (std::size_t l = 0; l < p.lights.size(); ++l) {
    const gw::model::SignalTiming& light = p.lights[l];
    if (!(light.green_s > 0.0) || light.red_s < 0.0 || !std::isfinite(light.offset_s)) return false;
    const int point = light_point_index(light.position_m, p.s0_m, p.ds_m);
    if (!(point >= 1 && point <= steps)) continue;
    int at = light_count++;
    while (at > 0 && light_point[u(at - 1)] > point) {
      light_point[u(at)] = light_point[u(at - 1)];
      light_index[u(at)] = light_index[u(at - 1)];
      --at;
    }
    light_point[u(at)] = point;
    light_index[u(at)] = static_cast<int>(l);
  }
  return true;
}

int RouteGrid::speed_limit_index(int point) const {
  const double limit = problem->speed_limit_at(problem->s0_m + point * problem->ds_m);
  const double idx = std::floor(limit / dv + 1e-9);
  if (idx < 0.0) return -1;
  return idx > nv - 1 ? nv - 1 : static_cast<int>(idx);
}

}  // namespace gw::fw

#include "firmware/strategy/role_decision.hpp"

namespace gw::fw {

RoleDecision decide_role(const Prediction& p, const gw::model::SignalTiming* lights, int light_count,
                         double min_avg_motor_eff) {
  RoleDecision d;
  d.light_count = light_count;
  d.threshold = min_avg_motor_eff;
  d.avg_motor_eff = p.energy.avg_motor_eff();
  d.prediction_finished = p.finished;
  for (int i = 0; i < light_count && i < kMaxLights; ++i) {
    const auto u = static_cast<unsigned>(i);
    const bool reached = i < p.arrivals;
    d.arrival_s[u] = reached ? p.arrival_s[u] : -1.0;
    d.arrival_green[u] = reached && lights[i].is_green(p.arrival_s[u]);
    if (!d.arrival_green[u] && d.first_red_light < 0) d.first_red_light = i;
  }
  d.condition1_ok = p.finished && d.first_red_light < 0;
  d.condition2_ok = d.avg_motor_eff >= min_avg_motor_eff;
  if (!d.condition1_ok) {
    d.leader = true;
    d.reason = RoleReason::condition1;
  } else if (!d.condition2_ok) {
    d.leader = true;
    d.reason = RoleReason::condition2;
  }
  return d;
}

}  // namespace gw::fw

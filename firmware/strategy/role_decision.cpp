#include "firmware/strategy/role_decision.hpp"

namespace gw::fw {

RoleDecision decide_role(const Prediction& p, const RouteLights& lights, double min_avg_motor_eff) {
  RoleDecision d;
  d.light_count = static_cast<int>(lights.size());
  d.threshold = min_avg_motor_eff;
  d.avg_motor_eff = p.energy.avg_motor_eff();
  d.prediction_finished = p.finished;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const bool reached = i < p.arrival_s.size();
    d.arrival_s[i] = reached ? p.arrival_s[i] : -1.0;
    d.arrival_green[i] = reached && lights[i].is_green(p.arrival_s[i]);
    if (!d.arrival_green[i] && d.first_red_light < 0) d.first_red_light = static_cast<int>(i);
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

#include "firmware/strategy/motion_profile.hpp"

namespace gw::fw {

void profile_from_plan(const PlanResult& plan, MotionProfile& out) {
  out.origin = ProfileOrigin::planned;
  out.point_count = plan.point_count;
  out.s0_m = plan.s0_m;
  out.ds_m = plan.ds_m;
  for (int k = 0; k < plan.point_count; ++k) {
    const auto u = static_cast<unsigned>(k);
    out.v_mps[u] = plan.v_mps[u];
    out.t_s[u] = plan.t_s[u];
    out.a_mps2[u] = plan.a_mps2[u];
  }
  hold_terminal_speed(out);
}

void hold_terminal_speed(MotionProfile& p) {
  int k = p.point_count - 1;
  if (k < 1) return;
  // Walk back over the monotone slow-down that ends the profile.
  while (k > 0 && p.v_mps[static_cast<unsigned>(k - 1)] > p.v_mps[static_cast<unsigned>(k)]) --k;
  const double v_hold = p.v_mps[static_cast<unsigned>(k)];
  if (k == p.point_count - 1 || v_hold <= 0.0) return;
  for (int j = k; j + 1 < p.point_count; ++j) {
    const auto u = static_cast<unsigned>(j);
    p.v_mps[u + 1] = v_hold;
    p.a_mps2[u] = 0.0;
    p.t_s[u + 1] = p.t_s[u] + p.ds_m / v_hold;
  }
}

MotionSample ProfileTimeCursor::at(double t_s) {
  if (p_ == nullptr) return {};
  const int n = p_->point_count;
  if (n <= 0) return {};
  if (t_s <= p_->t_s[0]) return {p_->s0_m, p_->v_mps[0], 0.0};
  while (k_ + 1 < n && p_->t_s[static_cast<unsigned>(k_ + 1)] <= t_s) ++k_;
  const auto k = static_cast<unsigned>(k_);
  if (k_ + 1 >= n) {
    const double tau = t_s - p_->t_s[k];
    return {p_->position(k_) + p_->v_mps[k] * tau, p_->v_mps[k], 0.0};
  }
  const double tau = t_s - p_->t_s[k];
  const double a = p_->a_mps2[k];
  double v = p_->v_mps[k] + a * tau;
  if (v < 0.0) v = 0.0;
  double s = p_->position(k_) + p_->v_mps[k] * tau + 0.5 * a * tau * tau;
  const double s_next = p_->position(k_ + 1);
  if (s > s_next) s = s_next;
  return {s, v, a};
}

}  // namespace gw::fw

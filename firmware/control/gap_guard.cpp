// Gap guard: see gap_guard.hpp for the kinematics.
#include "firmware/control/gap_guard.hpp"

namespace gw::fw {

double gap_guard_decel(const GapGuardInputs& in, double limit_mps2) {
  const double v = in.speed_mps > 0.0 ? in.speed_mps : 0.0;
  double vp = v + in.gap_rate_mps;
  if (vp < 0.0) vp = 0.0;
  const double w = v - vp;  // closing speed
  const double bp = in.ahead_decel_mps2 > 0.0 ? in.ahead_decel_mps2 : 0.0;
  if (v <= 0.0) return 0.0;
  const double g = in.gap_m - in.floor_m - (w > 0.0 ? w * in.lag_s : 0.0);
  if (g <= 0.0) return w > -in.opening_mps ? limit_mps2 : 0.0;
  double b = 0.0;
  if (bp <= 0.0) {
    if (w > 0.0) b = w * w / (2.0 * g);
  } else {
    b = v * v / (2.0 * (g + vp * vp / (2.0 * bp)));
    const double tp = vp / bp;
    if (w > 0.0 && b > bp && w / (b - bp) <= tp) {
      const double b_meet = bp + w * w / (2.0 * g);
      if (b_meet > b) b = b_meet;
    }
  }
  return b < limit_mps2 ? b : limit_mps2;
}

double AheadAccelEstimator::update(double now_s, double gap_rate_mps, double own_accel_mps2, double filter_s) {
  own_accel_ = own_accel_mps2;
  if (have_ && now_s > t_s_) {
    const double dt = now_s - t_s_;
    const double raw = (gap_rate_mps - rate_) / dt;
    const double k = filter_s > dt ? dt / filter_s : 1.0;  // forward-Euler step of the low-pass
    rate_dot_ += k * (raw - rate_dot_);
  } else if (!have_) {
    rate_dot_ = 0.0;
  }
  have_ = true;
  t_s_ = now_s;
  rate_ = gap_rate_mps;
  return accel();
}

}  // namespace gw::fw
